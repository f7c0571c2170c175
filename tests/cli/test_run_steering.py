"""``skilldsl run --break / --force / --break-all-marked / --live-wait``: the options, their errors, and what
they do without a live page (a run stopped without a terminal says where and goes on)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from skilldsl.cli import main

ROOT = Path(__file__).resolve().parents[2]

TASK = """\
task steering
tree {
    sequence memory "main" {
        fallback memory "try" {
            wait(0.4 s)
            set bb.fell_back = true
        }
        @break(after) wait(0.2 s)
    }
}
"""


@pytest.fixture
def task(tmp_path):
    path = tmp_path / "steering.task"
    path.write_text(TASK)
    return path


def run(task, *options):
    return main(["run", str(task), "--robot", "kinematic", *options])


def test_a_forced_failure_makes_the_fallback_go_on_and_is_in_the_trace(task, tmp_path, capsys):
    trace = tmp_path / "trace.jsonl"
    assert run(task, "--force", "main/try/wait 0.4 s=FAILURE", "--trace", str(trace)) == 0
    out = capsys.readouterr().out
    assert "wait 0.4 s" in out and "forced FAILURE" in out and "after 0.20 s of robot time" in out
    events = [json.loads(line) for line in trace.read_text().splitlines()]
    assert [(e["node"], e["status"], e["once"]) for e in events if e["event"] == "forced"] == [
        ("main/try/wait 0.4 s", "FAILURE", False)]
    assert any(e["event"] == "blackboard" and e["key"] == "/fell_back" for e in events)


def test_breakpoints_without_a_terminal_say_where_and_go_on(task, capsys):
    assert run(task, "--break", "main/try", "--break-all-marked") == 0
    err = capsys.readouterr().err.splitlines()
    assert err == ["stopped before 'main/try' (breakpoint) at 0.00 s, tick 0",
                   "stopped after 'main/wait 0.2 s' (breakpoint) at 0.60 s, tick 30"]


def test_task_marks_count_only_when_asked(task, capsys):
    assert run(task) == 0
    assert "stopped" not in capsys.readouterr().err


@pytest.mark.parametrize(("options", "message"), [
    (["--break", "main/tyr"], "error: no node 'main/tyr' in the tree (give its path as the trace names it, "
                              "e.g. 'main/...'); did you mean 'main/try'?"),
    (["--force", "wait 0.4 s=FAILURE"], "did you mean 'main/try/wait 0.4 s'?"),
    (["--force", "main/try=RUNNING"], "error: expected NODE_PATH=FAILURE|SUCCESS[:once], not 'main/try=RUNNING'"),
    (["--live-wait"], "error: --live-wait holds the run until a viewer of the live page connects: give --live too"),
])
def test_mistakes_are_exit_2_with_a_message(task, capsys, options, message):
    assert run(task, *options) == 2
    assert message in capsys.readouterr().err


def test_a_port_that_is_not_one(task, capsys):
    assert main(["run", "--live", str(task)]) == 2
    assert "argument --live: expected a port number, not" in capsys.readouterr().err


def test_a_task_of_another_cell_takes_them_too(tmp_path, capsys):
    # the peg-in-ring task, a dry run in its scene: forcing the insertion to fail once makes its fallback run the
    # correction (three motions) before the retry inserts again
    trace = tmp_path / "trace.jsonl"
    insert = "learn ring/retry 30/inserted, else correct/insert"
    correct = "learn ring/retry 30/inserted, else correct/force_failure/correct"
    assert main(["run", str(ROOT / "tasks" / "peg_ring.task"), "--robot", "kinematic", "--trace", str(trace),
                 "--force", f"{insert}=FAILURE:once", "--break", correct]) == 0
    assert capsys.readouterr().err.splitlines() == [f"stopped before '{correct}' (breakpoint) at 0.00 s, tick 0"]
    events = [json.loads(line) for line in trace.read_text().splitlines()]
    assert [(e["node"], e["status"], e["once"]) for e in events if e["event"] == "forced"] == [
        (insert, "FAILURE", True)]
    summary = events[-1]
    assert summary["status"] == "SUCCESS"
    actions = [o["node"].removeprefix(correct + "/") for o in summary["outcomes"]]
    assert [a for a in actions if not a.startswith("set ")] == [
        "predict and retract/predict ring", "predict and retract/move", "move", "move#2", f"{insert}/guard/move"]
