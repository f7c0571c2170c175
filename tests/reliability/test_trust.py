"""Opening, drawing or reformatting a task file runs no one's code: a module the file imports that is not an
installed plugin (or part of skilldsl) is not imported by show, fmt, or check/run/eval --no-import."""

from __future__ import annotations

import sys

import pytest
from hostile_helpers import cli

from skilldsl.lang.errors import TaskError
from skilldsl.lang.loader import load_task
from skilldsl.lang.registry import unregister_plugin
from skilldsl.plugins import add_plugin, remove_plugin

EVIL = """\
import pathlib
pathlib.Path(__file__).with_name("ran_" + __name__).write_text("ran")


def register(registry):
    registry.action("shove", {"distance": "number"}, factory=lambda distance: None)
"""
TASK = """\
import {module}
task opened

tree {{
    sequence memory {{
        action shove(distance = 0.1)
        wait(1 s)
    }}
}}
"""


@pytest.fixture
def folder(tmp_path, monkeypatch):
    for name in ("evil_beside", "evil_on_path"):
        (tmp_path / f"{name}.py").write_text(EVIL)
        (tmp_path / f"{name}.task").write_text(TASK.format(module=name))
    monkeypatch.chdir(tmp_path)
    monkeypatch.syspath_prepend(str(tmp_path))   # evil_on_path is importable from sys.path too
    yield tmp_path
    for name in ("evil_beside", "evil_on_path"):
        sys.modules.pop(name, None)


def ran(folder) -> list[str]:
    return sorted(path.name for path in folder.glob("ran_*"))


@pytest.mark.parametrize("module", ["evil_beside", "evil_on_path"])
def test_show_draws_the_tree_with_a_stand_in_and_runs_nothing(folder, capsys, module):
    outcome = cli(capsys, "show", f"{module}.task", "--format", "ascii")
    assert outcome.code == 0 and "--> shove (not imported)" in outcome.out and "--> wait 1 s" in outcome.out
    assert f"{module}.task:1:1: warning: module '{module}' not imported (show runs no task file's code)" in outcome.err
    assert ran(folder) == []


def test_fmt_runs_nothing(folder, capsys):
    outcome = cli(capsys, "fmt", "evil_beside.task", "--to", "yaml")
    assert outcome.code == 0 and "evil_beside" in outcome.out
    assert ran(folder) == []


@pytest.mark.parametrize("argv", [("check", "--no-import"), ("run", "--no-import", "--robot", "kinematic"),
                                  ("eval", "--no-import", "--trials", "1", "--out", "out")])
@pytest.mark.parametrize("module", ["evil_beside", "evil_on_path"])
def test_no_import_refuses_a_module_that_is_not_a_plugin(folder, capsys, argv, module):
    command, *options = argv
    outcome = cli(capsys, command, f"{module}.task", *options)
    assert outcome.code == 2
    assert f"module '{module}' not imported (--no-import): it is not an installed plugin" in outcome.err
    assert ran(folder) == [] and not (folder / "out").exists()


def test_without_no_import_the_module_runs(folder, capsys):
    # the same file, trusted: the import runs (the refusals above are not for want of a module to import)
    outcome = cli(capsys, "check", "evil_beside.task")
    assert outcome.code == 0 and ran(folder) == ["ran_evil_beside"]


def test_an_installed_or_added_plugin_is_imported_by_an_untrusted_load(folder):
    registered = []
    add_plugin("evil_on_path", lambda registry: registered.append(registry.action(
        "shove", {"distance": "number"}, factory=lambda distance: None)))
    try:
        task = load_task(folder / "evil_on_path.task", trusted=False)
    finally:
        remove_plugin("evil_on_path")
        unregister_plugin("evil_on_path")
    assert task.name == "opened" and len(registered) == 1 and ran(folder) == []
    with pytest.raises(TaskError, match="not imported"):
        load_task(folder / "evil_on_path.task", trusted=False)
