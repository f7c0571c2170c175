"""Pre-conditions and post-actions on any node (BehaviorTree.CPP's _skipIf, _successIf, _failureIf, _while,
_onSuccess, _onFailure, _onHalted, _post), issue 12: both syntaxes, printing back, checking, and their
semantics when ticked, with SKIPPED in the trace."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from lang_helpers import parse

from skilldsl import api
from skilldsl.lang import ast
from skilldsl.lang.format import to_task, to_yaml
from skilldsl.robot.kinematic import KinematicRobot

TASK = """task t

tree {
    sequence memory {
        set bb.n = 0, bb.done = true
        @skip_if(bb.done) @on_success(bb.n = bb.n + 100)
        set bb.skipped_ran = true
        @failure_if(bb.n > 5) @on_failure(bb.vetoed = true)
        set bb.ran = true
        @success_if(bb.n == 0) @on_success(bb.n = bb.n + 1) @post(bb.posts = 1)
        set bb.never = true
        @on_success(bb.n = bb.n + 10, bb.m = bb.n)
        wait(0.1 s)
        fallback memory {
            @skip_if(true)
            set bb.fallback_skipped = true
            set bb.fallback_next = true
        }
    }
}
"""

YAML = """task: t
tree:
  sequence: memory
  children:
  - set: {n: 0, done: true}
  - {set: skipped_ran, value: true, _skip_if: bb.done, _on_success: {n: bb.n + 100}}
  - {set: ran, value: true, _failure_if: bb.n > 5, _on_failure: {vetoed: true}}
  - {set: never, value: true, _success_if: bb.n == 0, _on_success: {n: bb.n + 1}, _post: {posts: 1}}
  - {wait: 0.1 s, _on_success: {n: bb.n + 10, m: bb.n}}
  - fallback: memory
    children:
    - {set: fallback_skipped, value: true, _skip_if: true}
    - {set: fallback_next, value: true}
"""


def run(tmp_path, text, name="t.task"):
    path = tmp_path / name
    path.write_text(text)
    trace = tmp_path / "trace.jsonl"
    result = api.run_task(api.compile(api.load_task(path)), robot=KinematicRobot(), trace=trace)
    events = [json.loads(line) for line in trace.read_text().splitlines()]
    board = {e["key"].lstrip("/"): e["value"] for e in events if e["event"] == "blackboard"}
    return result, events, board


def test_both_syntaxes_give_the_same_ast_and_print_back():
    task = parse(TASK)
    assert parse(YAML, "yaml") == task
    assert parse(to_yaml(task), "yaml") == task and to_task(task) == TASK
    skip = task.tree.children[1]
    assert [h.kind for h in skip.hooks] == ["skip_if", "on_success"]
    assert skip.hooks[0].condition == ast.Blackboard("done")
    assert skip.hooks[1].assignments == (ast.Option("n", ast.Binary("+", ast.Blackboard("n"), ast.Number(100))),)


def test_hooks_are_kept_in_their_checking_order_however_written():
    written = parse("task t\ntree { @post(bb.a = 1) @while(true) @on_failure(bb.b = 2) @failure_if(false) "
                    "wait(1 s) }\n")
    assert [h.kind for h in written.tree.hooks] == ["failure_if", "while", "on_failure", "post"]


@pytest.mark.parametrize("text", [TASK, YAML])
def test_the_semantics(tmp_path, text):
    result, events, board = run(tmp_path, text, "t.yaml" if text is YAML else "t.task")
    assert result.status == "SUCCESS"
    assert "skipped_ran" not in board  # skipped: not run, and no post-action (a skip is not a completion)
    assert board["ran"] is True and "vetoed" not in board  # failure_if was false: the node ran
    assert "never" not in board  # success_if decided for the node: not run
    assert board["posts"] == 1  # post runs after on_success, also when a pre-condition decided
    assert board["n"] == 11 and board["m"] == 11  # on_success assigns in order, each seeing the one before
    assert "fallback_skipped" not in board and board["fallback_next"] is True  # skipped: the fallback goes on
    skipped = [e["node"] for e in events if e["event"] == "status" and e["to"] == "SKIPPED"]
    assert skipped == ["sequence/skip_if bb.done; on_success bb.n", "sequence/fallback/skip_if true"]
    assert result.node_status["sequence/skip_if bb.done; on_success bb.n"] == "SKIPPED"


def test_while_halts_a_running_node_and_on_halted_runs(tmp_path):
    task = """task t
tree {
    sequence memory {
        set bb.go = true
        parallel all {
            @while(bb.go) @on_halted(bb.halted = true) @post(bb.post = true)
            wait(1 s)
            sequence memory {
                wait(0.2 s)
                set bb.go = false
                wait(0.2 s)
            }
        }
    }
}
"""
    result, events, board = run(tmp_path, task)
    assert result.status == "SUCCESS"  # the skipped wait counts as done for the parallel
    assert board["halted"] is True and "post" not in board  # halted, not completed
    waits = [e for e in events if e["event"] == "status" and e["node"].endswith("wait 1 s")]
    assert [(e["from"], e["to"]) for e in waits] == [("INVALID", "RUNNING"), ("RUNNING", "INVALID")]
    (halted,) = [e for e in events if e["event"] == "halted"]
    # bb.go turned false at t = 0.2 s, after the hooked wait was ticked: it is halted at the next tick
    assert halted["node"].endswith("wait 1 s") and halted["t"] == pytest.approx(0.22)


def test_pre_conditions_other_than_while_are_checked_only_when_the_node_starts(tmp_path):
    task = """task t
tree {
    sequence memory {
        set bb.stop = false
        parallel all {
            @failure_if(bb.stop) wait(0.2 s)
            sequence memory { wait(0.05 s) set bb.stop = true }
        }
    }
}
"""
    result, _, _ = run(tmp_path, task)
    assert result.status == "SUCCESS"


def test_a_condition_that_cannot_be_evaluated_fails_the_node_located(tmp_path):
    result, events, _ = run(tmp_path, "task t\ntree {\n    @skip_if(bb.missing) wait(1 s)\n}\n")
    assert result.status == "FAILURE"
    assert any("skip_if" in e.get("message", "") and "missing" in e.get("message", "") for e in events)


@pytest.mark.parametrize("text, message", [
    ("@skip_if(bb.a = 1) wait(1 s)", "skip_if takes a condition, not assignments"),
    ("@on_success(bb.a) wait(1 s)", "on_success takes blackboard assignments"),
    ("@skip(true) wait(1 s)", "unknown pre- or post-condition '_skip'"),
    ("@skip_if(1 + 2) wait(1 s)", "the condition of skip_if must be a bool, not a number"),
])
def test_errors(check, text, message):
    messages = [d.message for d in check(f"task t\ntree {{\n    {text}\n}}\n")]
    assert any(m.startswith(message) for m in messages), messages


def test_yaml_errors(check):
    messages = [d.message for d in check("task: t\ntree: {wait: 1, _onSuccess: {a: 1}, _skip_if: {a: 1}}\n",
                                         syntax="yaml")]
    assert messages[0].startswith("unknown pre- or post-condition '_onSuccess'")
    assert "skip_if takes a condition, not assignments" in messages


def test_the_schema_accepts_hooks_and_refuses_unknown_ones():
    jsonschema = pytest.importorskip("jsonschema")
    import yaml

    from skilldsl.lang.schema import task_schema

    jsonschema.validate(yaml.safe_load(YAML), task_schema())
    for node in ({"wait": 1, "_skipIf": "true"}, {"skill": "s", "goal": "tcp()", "_skipIf": "true"},
                 {"wait": 1, "_on_success": "bb.a = 1"}):
        with pytest.raises(jsonschema.ValidationError):
            jsonschema.validate({"task": "t", "tree": node}, task_schema())
    jsonschema.validate({"task": "t", "tree": {"skill": "s", "goal": "tcp()", "_while": "true"}}, task_schema())


def test_editors_complete_and_document_them(tmp_path):
    from skilldsl.lsp.analysis import analyse
    from skilldsl.lsp.completion import complete
    from skilldsl.lsp.symbols import lookup

    path = tmp_path / "t.task"
    analysis = analyse(path, TASK)
    line = TASK.splitlines().index("        @skip_if(bb.done) @on_success(bb.n = bb.n + 100)") + 1
    assert {s.name for s in complete(analysis, line, 10)} == set(ast.HOOK_KINDS)  # after "@"
    assert "bb.skipped_ran" in {s.name for s in complete(analysis, line, 21)}  # after "bb."
    assert "bb.vetoed" in {s.name for s in complete(analysis, line, 21)}  # written by a post-action
    assert lookup("while", None).doc.startswith("Skipped if the condition is false")
    assert lookup("_on_halted", None).detail == "@on_halted(bb.name = value, ...)"


def test_show_status_and_the_replay_page_show_skipped(tmp_path):
    from skilldsl.replay import page
    from skilldsl.replay.page import load_source
    from skilldsl.replay.status_tree import status_tree

    run(tmp_path, TASK)
    trace, _ = load_source(str(tmp_path / "trace.jsonl"))
    drawn = status_tree(api.compile(api.load_task(tmp_path / "t.task")).root, trace)
    assert "skip_if bb.done; on_success bb.n [SKIPPED] -- skip_if is true" in drawn
    assert "set skipped_ran [INVALID]" in drawn  # never ticked
    script = Path(page.__file__).parent / "assets" / "replay.js"
    assert 'SKIPPED: "#' in script.read_text()  # coloured, not drawn as INVALID
