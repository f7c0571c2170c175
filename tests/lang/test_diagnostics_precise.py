"""Diagnostics point at the offending text, once: no duplicates, no cascades (issue 12)."""

from __future__ import annotations

import pytest
from lang_helpers import make_skill

from skilldsl.lang.errors import did_you_mean, edit_distance


def located(diagnostics):
    return [(d.span.line, d.span.column, d.message) for d in diagnostics]


def test_deep_brackets_are_reported_at_the_first_bracket_too_deep(check):
    text = "task t\n\n\n\n\ntree { condition " + "(" * 300 + "1" + ")" * 300 + " > 0 }\n"
    assert located(check(text)) == [(6, 17 + 64, "nesting deeper than 64 levels")]


def test_deep_brackets_in_a_yaml_expression_are_reported_where_they_are(check):
    text = "task: t\ntree:\n  condition: '" + "(" * 70 + "1" + ")" * 70 + " > 0'\n"
    assert located(check(text, "yaml")) == [(3, 15 + 64, "expression nested deeper than 64 levels")]


@pytest.mark.parametrize("syntax, text, at", [
    ("task", 'task t\nskill pick {\n    path: "pick"\n\n\n    encoder: gmm\n}\ntree { skill pick(goal = tcp()) }\n',
     (6, 14)),
    ("yaml", "task: t\nskills:\n  pick:\n    path: pick\n    encoder: gmm\ntree: {skill: pick, goal: tcp()}\n",
     (5, 14)),
])
def test_an_unknown_encoder_is_reported_at_its_name_with_the_nearest_spelling(check, tmp_path, syntax, text, at):
    make_skill(tmp_path / "pick")
    (diagnostic,) = check(text, syntax)
    assert (diagnostic.span.line, diagnostic.span.column, diagnostic.message) == (*at, "unknown encoder 'gmm'")
    assert diagnostic.hint == "did you mean 'gmr'?"


def test_did_you_mean_prefers_the_fewest_edits():
    assert edit_distance("gmm", "gmr") == 1 and edit_distance("gmm", "tpgmm") == 2
    assert edit_distance("esquence", "sequence") == 1  # a swap is one edit
    assert did_you_mean("gmm", ["dmp", "rdmp", "gmr", "tpgmm", "gcbc"]) == "did you mean 'gmr'?"
    assert did_you_mean("drnk", ["drink", "box"]) == "did you mean 'drink'?"
    assert did_you_mean("zzzz", ["drink", "box"]) is None


def test_a_guard_without_condition_is_reported_once(check):
    assert [m for _, _, m in located(check("task t\ntree { guard { } }\n"))] == ["guard needs a condition"]


def test_an_unknown_gripper_command_is_reported_once_at_the_command(check):
    assert located(check("task t\ntree { gripper half }\n")) == [(2, 16, "unknown gripper command 'half'")]
    assert located(check("task: t\ntree: {gripper: half}\n", "yaml")) == [(2, 17, "unknown gripper command 'half'")]


def test_a_skill_without_path_is_not_also_a_missing_folder(check):
    assert [m for _, _, m in located(check("task t\nskill pick { encoder: gmr }\ntree { wait(1 s) }\n"))] == [
        "skill 'pick' needs a path (its skill folder)"]


def test_a_failed_import_does_not_make_every_use_unknown(check):
    found = located(check("task t\nimport no_such_module_xyz\ntree { sequence memory {\n"
                          "  action beep(times = 2)\n  action beep(times = 3)\n  condition cup_full(1)\n} }\n"))
    assert found == [(2, 1, "module 'no_such_module_xyz' not found")]


def test_an_unknown_node_kind_under_a_decorator_is_not_also_a_missing_child(check):
    found = located(check("task: t\ntree:\n  retry: 2\n  child: {sequense: memory}\n", "yaml"))
    assert [m for _, _, m in found] == ["unknown node kind 'sequense'"]
