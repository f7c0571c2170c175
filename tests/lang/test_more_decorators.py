"""delay, run_once, keep_running_until_failure, retry and repeat without a limit (issue 12): parsed the same
from both syntaxes, printed back, checked, and ticked with BehaviorTree.CPP's semantics on the robot clock."""

from __future__ import annotations

import json

import pytest
from lang_helpers import parse

from skilldsl import api
from skilldsl.lang import ast
from skilldsl.lang.format import to_task, to_yaml
from skilldsl.robot.kinematic import KinematicRobot

TASK = """task t

tree {
    sequence memory {
        set bb.n = 0
        retry(forever) {
            sequence memory {
                set bb.n = bb.n + 1
                condition bb.n >= 3
            }
        }
        delay(0.5 s) {
            set bb.after = bb.n
        }
        run_once {
            set bb.once = bb.n
        }
        fallback memory {
            keep_running_until_failure {
                sequence memory {
                    set bb.n = bb.n + 1
                    condition bb.n < 6
                }
            }
            condition bb.n == 6
        }
        repeat(forever) {
            condition bb.n < 6
        }
    }
}
"""


def test_both_syntaxes_give_the_same_ast_and_print_back():
    task = parse(TASK)
    assert parse(to_yaml(task), "yaml") == task and parse(to_task(task)) == task and to_task(task) == TASK
    kinds = [type(child) for child in task.tree.children]
    assert kinds[1:4] == [ast.Retry, ast.Delay, ast.RunOnce] and task.tree.children[1].forever
    assert "retry: forever" in to_yaml(task) and "delay: 0.5 s" in to_yaml(task)


def test_the_semantics_on_the_robot_clock(tmp_path):
    path = tmp_path / "t.task"
    path.write_text(TASK)
    trace = tmp_path / "trace.jsonl"
    result = api.run_task(api.compile(api.load_task(path)), robot=KinematicRobot(), trace=trace)
    writes = [(e["t"], e["key"], e["value"]) for e in map(json.loads, trace.read_text().splitlines())
              if e["event"] == "blackboard"]
    assert [w[2] for w in writes if w[1] == "/n"] == [0, 1, 2, 3, 4, 5, 6]  # retried until n >= 3
    (after,) = [w for w in writes if w[1] == "/after"]
    assert after[0] == pytest.approx(0.04 + 0.5)  # the delay started at the third tick
    assert [w[2] for w in writes if w[1] == "/once"] == [3]
    # keep_running_until_failure re-ran its child until n < 6 failed; repeat(forever) ended at its failure
    assert result.status == "FAILURE" and "bb.n < 6" in result.reason


def test_run_once_does_not_tick_its_child_again(tmp_path):
    path = tmp_path / "t.task"
    path.write_text("task t\ntree { sequence memory {\n  set bb.k = 0\n  repeat(3) { sequence memory {\n"
                    "    run_once { set bb.k = bb.k + 1 }\n    set bb.seen = bb.k\n  } }\n"
                    "  condition bb.k == 1\n} }\n")
    assert api.run_task(api.compile(api.load_task(path)), robot=KinematicRobot()).status == "SUCCESS"


@pytest.mark.parametrize("body, message", [
    ("delay(2 m) { wait(1 s) }", "the delay is a time: use s or ms, not m"),
    ("delay(1 s) { }", "delay has no child"),
    ("run_once(2) { wait(1 s) }", "run_once takes no argument"),
    ("retry { wait(1 s) }", "retry needs a number of times (or forever)"),
])
def test_their_errors(check, body, message):
    assert [d.message for d in check(f"task t\ntree {{ {body} }}\n")] == [message]


def test_forever_cannot_name_a_parameter(check):
    assert "'forever' is reserved" in check("task t\nparam forever: number = 2\ntree { wait(1 s) }\n")[0].message
