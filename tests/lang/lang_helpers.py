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


# a subtree with all three port directions, shared by the blackboard tests of the language and of the run
COUNT_SUBTREE = """subtree count(inout n: number, out last: vector, in step: number = 1) {
    sequence memory {
        set bb.mine = 5
        set bb.n = bb.n + bb.step
        set bb.last = (bb.n, bb.mine, 0)
    }
}
"""


def run_traced(tmp_path, text):
    """Run task ``text`` (written to tmp_path/t.task) on the kinematic robot with a trace -> (result, trace
    events, the task file's path)."""
    import json

    from skilldsl import api
    from skilldsl.robot.kinematic import KinematicRobot

    path = tmp_path / "t.task"
    path.write_text(text)
    trace = tmp_path / "trace.jsonl"
    result = api.run_task(api.compile(api.load_task(path)), robot=KinematicRobot(), trace=trace)
    return result, [json.loads(line) for line in trace.read_text().splitlines()], str(path)


def blackboard_writes(events) -> list:
    """The (key, value) of every blackboard write in trace ``events``."""
    return [(e["key"], e["value"]) for e in events if e["event"] == "blackboard"]
