"""switch on a value (BehaviorTree.CPP's Switch2-6: cases plus a default), issue 12: both syntaxes, printing
back, checking, and its semantics when ticked."""

from __future__ import annotations

import pytest
from lang_helpers import blackboard_writes, parse, run_traced

from skilldsl.lang import ast
from skilldsl.lang.format import to_task, to_yaml

TASK = """task t

tree {
    sequence memory {
        set bb.mode = 2
        switch(bb.mode) {
            case(1) {
                set bb.got = "one"
            }
            case(2) {
                sequence memory {
                    set bb.got = "two"
                    wait(0.1 s)
                }
            }
            default {
                set bb.got = "other"
            }
        }
    }
}
"""

YAML = """task: t
tree:
  sequence: memory
  children:
  - {set: mode, value: 2}
  - switch: bb.mode
    cases:
    - {case: 1, child: {set: got, value: '"one"'}}
    - case: 2
      child:
        sequence: memory
        children:
        - {set: got, value: '"two"'}
        - {wait: 0.1 s}
    default: {set: got, value: '"other"'}
"""


def run(tmp_path, text):
    result, events, _ = run_traced(tmp_path, text)
    return result, events, [(key.lstrip("/"), value) for key, value in blackboard_writes(events)]


def test_both_syntaxes_give_the_same_ast_and_print_back():
    task = parse(TASK)
    assert parse(YAML, "yaml") == task and parse(to_yaml(task), "yaml") == task and to_task(task) == TASK
    switch = task.tree.children[1]
    assert switch.variable == ast.Blackboard("mode") and switch.cases == (ast.Number(1), ast.Number(2))
    assert isinstance(switch.default, ast.SetBlackboard) and len(switch.children) == 3


@pytest.mark.parametrize("mode, got", [(1, "one"), (2, "two"), (7, "other")])
def test_the_matching_case_runs_else_the_default(tmp_path, mode, got):
    result, _, writes = run(tmp_path, TASK.replace("set bb.mode = 2", f"set bb.mode = {mode}"))
    assert result.status == "SUCCESS" and [v for k, v in writes if k == "got"] == [got]


def test_without_a_default_no_match_is_a_failure(tmp_path):
    text = TASK.replace('            default {\n                set bb.got = "other"\n            }\n', "")
    result, _, writes = run(tmp_path, text.replace("set bb.mode = 2", "set bb.mode = 3"))
    assert result.status == "FAILURE" and "no case matches 3" in result.reason
    assert not [k for k, _ in writes if k == "got"]


def test_a_change_of_value_halts_the_running_case(tmp_path):
    text = """task t
tree {
    sequence memory {
        set bb.mode = "wait"
        parallel one {
            switch(bb.mode) {
                case("wait") { wait(1 s) }
                default { wait(0.05 s) }
            }
            sequence memory { wait(0.1 s) set bb.mode = "go" wait(1 s) }
        }
    }
}
"""
    result, events, _ = run(tmp_path, text)
    assert result.status == "SUCCESS"
    halted = [e for e in events if e["event"] == "halted"]
    assert halted[0]["node"].endswith('switch bb.mode: "wait", default/wait 1 s')
    assert halted[0]["t"] == pytest.approx(0.12)  # the tick after bb.mode changed at t = 0.1 s
    default = [e for e in events if e["event"] == "status" and e["node"].endswith("default/wait 0.05 s")]
    assert default[0]["to"] == "RUNNING" and default[-1]["to"] == "SUCCESS"


@pytest.mark.parametrize("body, message", [
    ('switch(bb.m) { case(1) { wait(1 s) } case(1) { home } }', "case 1 is already handled at"),
    ('switch(1 + 1) { case("a") { wait(1 s) } }', "a case must be a number, not a string"),
    ("switch(bb.m) { case(1) { wait(1 s) home } }", "expected one node here, found 2"),
])
def test_errors(check, body, message):
    messages = [d.message for d in check(f"task t\ntree {{ {body} }}\n")]
    assert any(m.startswith(message) for m in messages), messages


def test_yaml_errors(check):
    messages = [d.message for d in check("task: t\ntree: {switch: bb.m, cases: [{case: 1}, {child: {home: }}]}\n",
                                         syntax="yaml")]
    assert messages == ["case has no child", "a case is a mapping {case: VALUE, child: NODE}"]
