"""Every validation error, with its line and column; all errors of a file at once."""

from __future__ import annotations

import pytest
from lang_helpers import make_skill

HEAD = """task t
marker drink = 1
marker box = 2
skill pick {
    path: "skills/pick"
    encoder: gmr
}
"""  # 7 lines; the tree of each case starts on line 8


def located(diagnostics):
    return [(d.span.line, d.span.column, d.message) for d in diagnostics]


@pytest.fixture
def run(check, tmp_path):
    make_skill(tmp_path / "skills" / "pick")

    def go(text, syntax="task"):
        return located(check(text, syntax))

    return go


TREE_CASES = [
    # (tree line 8, expected line, column, message fragment)
    ("tree { skill pik(goal = pose(drink)) }", 8, 8, "unknown skill 'pik'"),
    ("tree { skill pick(goal = pose(drnk)) }", 8, 31, "unknown parameter or marker 'drnk'"),
    ("tree { skill pick(goal = pose(drink).ofset(1, 2, 3)) }", 8, 26, "unknown method 'ofset' of a pose"),
    ("tree { skill pick(goal = pose(drink).offset(1, 2)) }", 8, 26, ".offset() takes 1 or 3 arguments, not 2"),
    ("tree { skill pick(goal = (1, 2, 3)) }", 8, 26, "the goal must be a pose, not a vector"),
    ("tree { skill pick(goal = pose(drink), speed = 2) }", 8, 39, "unknown parameter 'speed' of skill 'pick'"),
    ("tree { skill pick }", 8, 8, "skill 'pick' needs a goal"),
    ("tree { condition marker_visble(box) }", 8, 18, "unknown function or predicate 'marker_visble'"),
    ("tree { condition marker_visible(box, drink) }", 8, 18, "marker_visible() takes 1 argument, not 2"),
    ("tree { condition near(tcp(), pose(box), 1 cm) }", 8, 18, "near() takes 4 arguments, not 3"),
    ("tree { condition pose(box) }", 8, 18, "a condition must be a bool, not a pose"),
    ("tree { condition 1 + true > 2 }", 8, 18, "unsupported operands for '+': number and bool"),
    ("tree { condition pose(box) == 3 }", 8, 18, "cannot compare a pose with a number"),
    ("tree { condition near(tcp(), pose(box), 1 cm, 10) }", 8, 47, "the angle given to near() needs a unit"),
    ("tree { skill pick(goal = pose(box).rotate(z, 1 cm)) }", 8, 46, "argument 2 of .rotate() takes deg or rad"),
    ("tree { skill pick(goal = pose(box).offset(1 s, 0, 0)) }", 8, 43, "argument 1 of .offset() takes m or cm"),
    ("tree { sequence memory { } }", 8, 8, "sequence has no children"),
    ("tree { fallback reactive { } }", 8, 8, "fallback has no children"),
    ("tree { retry(3) { } }", 8, 8, "retry has no child"),
    ("tree { invert { } }", 8, 8, "invert has no child"),
    ("tree { retry(3) { wait(1) wait(2) } }", 8, 27, "retry takes exactly one child, not 2"),
    ("tree { retry(2.5) { wait(1) } }", 8, 14, "the count of retry must be a whole number"),
    ("tree { timeout(5 m) { wait(1) } }", 8, 16, "the timeout is a time"),
    ("tree { sequence { wait(1) } }", 8, 8, "sequence needs its semantics: memory or reactive"),
    ("tree { sequence memoryy { wait(1) } }", 8, 17, "unknown sequence mode 'memoryy'"),
    ("tree { parallel some { wait(1) } }", 8, 17, "unknown parallel policy 'some'"),
    ("tree { parallel threshold(success = 3) { wait(1) wait(2) } }", 8, 37,
     "parallel success threshold 3 is more than the 2 children"),
    ("tree { parallel all(success = 1) { wait(1) } }", 8, 31, "thresholds only apply to 'parallel threshold'"),
    ("tree { gripper shut }", 8, 16, "unknown gripper command 'shut'"),
    ("tree { predict nothing }", 8, 8, "unknown policy 'nothing'"),
    ("tree { action jump(height = 1) }", 8, 8, "unknown action 'jump'"),
    ("tree { subtree nope() }", 8, 8, "unknown subtree 'nope'"),
    ("tree { look(3) }", 8, 13, "what look looks for must be a marker, not a number"),
    ("tree { sequence reactive { skill pick(goal = pose(box)) wait(2 s) } }", 8, 57,
     "reactive sequence has 2 long-running children"),
    ("tree { sequence reactive { skill pick(goal = pose(box)) gripper close } }", 8, 57,
     "reactive sequence has 2 long-running children"),   # a gripper motion takes robot time too
    ("tree { condition bb.a > 1 (1, 2) }", 8, 27, "syntax error: unexpected '('"),
]


@pytest.mark.parametrize("tree, line, column, message", TREE_CASES, ids=[c[3][:40] for c in TREE_CASES])
def test_tree_error_located(run, tree, line, column, message):
    errors = run(HEAD + tree + "\n")
    assert any((l, c) == (line, column) and message in m for l, c, m in errors), errors


DECLARATION_CASES = [
    ("param n: number = true\ntree { wait(n) }", 8, 19, "the default of parameter 'n' must be a number, not a bool"),
    ("param n: numbr = 1\ntree { wait(1) }", 8, 10, "unknown parameter type 'numbr'"),
    ("param drink: number = 1\ntree { wait(1) }", 8, 7, "parameter 'drink' has the name of a marker"),
    ("marker drink = 3\ntree { wait(1) }", 8, 8, "duplicate marker 'drink'"),
    ("marker cup = 1\ntree { wait(1) }", 8, 8, "markers 'drink' and 'cup' have the same id 1"),
    ("skill pick { path: \"skills/pick\" }\ntree { wait(1) }", 8, 7, "duplicate skill 'pick'"),
    ("skill place { path: \"skills/place\" }\ntree { wait(1) }", 8, 7, "skill folder 'skills/place'"),
    ("skill place { path: \"skills\" }\ntree { wait(1) }", 8, 7, "skill 'place': no skill.yaml in skill folder"),
    ("skill place { encoder: gmr }\ntree { wait(1) }", 8, 7, "skill 'place' needs a path"),
    ("skill place { path: \"skills/pick\", encodr: gmr }\ntree { wait(1) }", 8, 36, "unknown key 'encodr'"),
    ("skill place { path: \"skills/pick\", encoder: gmmr }\ntree { wait(1) }", 8, 45, "unknown encoder 'gmmr'"),
    ("skill place { path: \"skills/pick\", encoder: gmr, hyperparameters: { n_comp: 3 } }\ntree { wait(1) }",
     8, 69, "unknown hyperparameter 'n_comp' of encoder 'gmr'"),
    ("policy p { inputs: [force()], outputs: [dx], hyperparameters: { rige: 1 } }\ntree { predict p }",
     8, 65, "unknown BLS hyperparameter 'rige'"),
    ("policy p { inputs: [force()], outputs: [dx], hyperparameters: { out_of_range: \"wrap\" } }\ntree { predict p }",
     8, 79, "BLS policy 'p': out_of_range must be one of 'allow', 'clip', 'raise', got 'wrap'"),
    ("policy p { inputs: [force()], outputs: [dx], hyperparameters: { ridge: 0 } }\ntree { predict p }",
     8, 72, "BLS policy 'p': ridge must be a positive number, got 0"),
    ("policy p { inputs: [holding()], outputs: [dx] }\ntree { predict p }", 8, 21,
     "a policy input must be a number or vector, not a bool"),
    ("policy p { inputs: [force()], outputs: [dx], predict_with: best }\ntree { predict p }", 8, 60,
     "unknown predict_with mode 'best'"),
    ("policy p { inputs: [force()], outputs: [dx], data: \"missing.csv\" }\ntree { predict p }", 8, 8,
     "data file 'missing.csv' of policy 'p' not found"),
    ("subtree a() { subtree b() }\nsubtree b() { subtree a() }\ntree { subtree a() }", 9, 15,
     "subtrees call each other in a cycle: a -> b -> a"),
    ("subtree a(m: marker) { look(m) }\ntree { subtree a() }", 9, 8, "subtree 'a' needs argument m"),
    ("subtree a(m: marker) { look(m) }\ntree { subtree a(m = 3) }", 9, 22, "argument 'm' must be a marker"),
    ("subtree a(m: marker) { look(m) }\ntree { subtree a(m = box, k = 1) }", 9, 27,
     "unknown argument 'k' of subtree 'a'"),
    ("subtree a(m: marker) { look(m) }\nsubtree a() { look }\ntree { subtree a(m = box) }", 9, 9,
     "duplicate subtree 'a'"),
    ("tree { wait(1) }\ntree { wait(2) }", 9, 1, "duplicate section 'tree'"),
    ("subtree a(look: marker) { look(look) }\ntree { subtree a(look = box) }", 8, 11,
     "'look' is a node keyword and cannot name a subtree parameter"),
    ("bogus x\ntree { wait(1) }", 8, 1, "syntax error: unexpected 'bogus'"),
]


@pytest.mark.parametrize("text, line, column, message", DECLARATION_CASES,
                         ids=[c[3][:40] for c in DECLARATION_CASES])
def test_declaration_error_located(run, text, line, column, message):
    errors = run(HEAD + text + "\n")
    assert any((l, c) == (line, column) and message in m for l, c, m in errors), errors


def test_all_errors_at_once_in_order(run):
    text = HEAD + ("tree {\n  sequence memory {\n    skill pik(goal = pose(box))\n    look(drnk)\n    wait(true)\n"
                   "  }\n}\n")
    errors = run(text)
    assert [(l, c) for l, c, _ in errors] == [(10, 5), (11, 10), (12, 10)]
    assert "did you mean" not in errors[0][2]


def test_did_you_mean_hints(check, tmp_path):
    make_skill(tmp_path / "skills" / "pick")
    found = check(HEAD + "tree { skill pik(goal = pose(drnk)) }\n")
    hints = {d.message: d.hint for d in found}
    assert hints["unknown skill 'pik'"] == "did you mean 'pick'?"
    assert hints["unknown parameter or marker 'drnk'"] == "did you mean 'drink'?"


def test_yaml_errors_located(run):
    text = """task: t
markers: {drink: 1}
skills:
  pick: {path: skills/pick}
tree:
  sequence: memory
  childs: []
  children:
    - skill: pick
      goal: pose(drnk)
    - wiat: 1
"""
    errors = run(text, "yaml")
    assert (7, 3, "unknown option 'childs' of sequence") in errors
    assert (10, 18, "unknown parameter or marker 'drnk'") in errors
    assert (11, 7, "unknown node kind 'wiat'") in errors


def test_yaml_keys_must_be_names(run):
    errors = run("task: t\nmarkers: {1: 3, ok: 4}\nparams: {a b: number}\ntree: {skill: pick, goal: pose(ok), 2x: 1}\n",
                 "yaml")
    assert (2, 11, "'1' is not a valid name for a marker (letters, digits and _)") in errors
    assert (3, 10, "'a b' is not a valid name for a parameter (letters, digits and _)") in errors
    assert (4, 37, "'2x' is not a valid name for an argument of skill 'pick' (letters, digits and _)") in errors


def test_yaml_duplicate_keys_and_aliases(run):
    errors = run("task: t\ntask: u\ntree: {wait: 1}\n", "yaml")
    assert (2, 1, "duplicate section 'task'") in errors
    errors = run("task: t\ntree: &a {wait: 1}\nx: *a\n", "yaml")
    assert any("aliases are not supported" in m for _, _, m in errors)


def test_render_shows_line_and_caret(check, tmp_path):
    from skilldsl.lang.errors import TaskError

    make_skill(tmp_path / "skills" / "pick")
    diags = check(HEAD + "tree { skill pick(goal = pose(drnk)) }\n")
    text = TaskError(diags).render()
    lines = text.splitlines()
    assert lines[0].endswith("t.task:8:31: error: unknown parameter or marker 'drnk'")
    assert lines[1] == "    tree { skill pick(goal = pose(drnk)) }"
    assert lines[2] == "    " + " " * 30 + "^~~~"
    assert lines[3] == "  hint: did you mean 'drink'?"
    assert lines[-1] == "1 error"


def test_self_calling_subtrees_are_reported_quickly(check):
    calls = " ".join(["subtree a()"] * 8)
    text = f"task t\nsubtree a() {{ sequence reactive {{ {calls} wait(1) }} }}\ntree {{ subtree a() }}\n"
    messages = [d.message for d in check(text)]
    assert any("cycle: a -> a" in m for m in messages)
