"""Helpers for the task-language tests (a uniquely named module: test folders share one import path)."""

from __future__ import annotations

import pytest

from skilldsl.lang.errors import Reporter, TaskError
from skilldsl.lang.loader import parse_text


def parse(text: str, syntax: str = "task", path: str | None = None):
    """The Task of ``text``; raises TaskError on any diagnostic."""
    reporter = Reporter()
    task = parse_text(text, path or f"test.{syntax}", reporter, syntax)
    reporter.raise_if_errors()
    return task


def diagnostics(text: str, syntax: str = "task", tmp_path=None, name: str | None = None) -> list:
    """Every diagnostic of ``text`` written to a file and loaded (validation included)."""
    from skilldsl.lang.loader import load_task

    path = tmp_path / (name or f"t.{syntax}")
    path.write_text(text)
    with pytest.raises(TaskError) as info:
        load_task(path)
    return info.value.diagnostics


def make_skill(folder, encoder: str = "gmr"):
    """A minimal skill folder (skill.yaml only) at ``folder``."""
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "skill.yaml").write_text(f"encoder: {encoder}\n")
    return folder
