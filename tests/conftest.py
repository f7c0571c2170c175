"""Shared fixtures: analytic demonstrations (see analytic_demos.py) and skill folders built from them, and Ctrl-C
delivered as a terminal delivers it."""

from __future__ import annotations

import signal
from pathlib import Path

import pytest
from analytic_demos import analytic_demo, make_demos, write_skill

from skilldsl.demos import Trajectory


@pytest.fixture
def analytic_demos() -> list[Trajectory]:
    """Five analytic demonstrations (see :func:`analytic_demo`)."""
    return make_demos(5)


@pytest.fixture
def demo_factory():
    """:func:`analytic_demo`, for tests that need a custom demonstration."""
    return analytic_demo


@pytest.fixture
def skill_dir(tmp_path) -> Path:
    """A skill folder ``tmp/pick`` with three analytic demonstrations and a fast gcbc configuration."""
    return write_skill(tmp_path / "pick", make_demos(3))


@pytest.fixture
def skill_writer(tmp_path):
    """``write(name, demos=None, yaml_text=None) -> Path``: build further skill folders under tmp_path."""

    def write(name: str, demos: list[Trajectory] | None = None, yaml_text: str | None = None) -> Path:
        return write_skill(tmp_path / name, make_demos(3) if demos is None else demos, yaml_text)

    return write


@pytest.fixture
def ctrl_c_delivered():
    """SIGINT raises KeyboardInterrupt in this process and has its default action in the processes it starts,
    for the test's duration, as under a terminal. A test run started in the background of a shell without job
    control inherits SIGINT ignored, and so would every ``skilldsl`` it starts (Python keeps an ignored SIGINT
    ignored), so a test of Ctrl-C would test nothing there."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, previous)
