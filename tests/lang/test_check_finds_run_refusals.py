"""`check` reports, located, what `run` would refuse before the first tick (issue 12)."""

from __future__ import annotations

import pytest
from lang_helpers import make_skill

from skilldsl.lang.loader import load_task


def located(diagnostics):
    return [(d.span.line, d.span.column, d.message) for d in diagnostics]


def test_a_count_from_a_parameter_must_be_whole(check):
    found = located(check("task t\nparam n: number = 2.5\ntree {\n    retry(n) { condition true }\n}\n"))
    assert found == [(4, 11, "the count of retry must be a whole number of at least 1, not 2.5")]


@pytest.mark.parametrize("count", ["2", "1 + 1", "4 / 2"])
def test_a_count_from_a_whole_parameter_expression_is_accepted(tmp_path, count):
    path = tmp_path / "t.task"
    path.write_text(f"task t\nparam n: number = {count}\ntree {{ repeat(n) {{ condition true }} }}\n")
    load_task(path)


def test_a_count_from_a_subtree_parameter_is_left_to_the_call(tmp_path):
    path = tmp_path / "t.task"
    path.write_text("task t\nparam n: number = 2.5\nsubtree s(n: number) { retry(n) { condition true } }\n"
                    "tree { subtree s(n = 2) }\n")
    load_task(path)


def test_division_by_a_constant_zero(check):
    found = located(check("task t\nparam zero: number = 0\ntree { sequence memory {\n"
                          "  condition 1 / 0 > 0\n  condition 2 / zero > 0\n  condition 1 / 2 > 0\n} }\n"))
    assert found == [(4, 13, "division by zero"), (5, 13, "division by zero")]


def test_hyperparameter_values_are_checked_at_the_value(check, tmp_path):
    make_skill(tmp_path / "pick")
    found = located(check('task t\nskill pick {\n    path: "pick"\n    encoder: gmr\n'
                          '    hyperparameters: { n_components: "four", max_iter: 0, reg_covar: 1e-6 }\n}\n'
                          "tree { skill pick(goal = tcp()) }\n"))
    assert found == [
        (5, 38, "encoder 'gmr': n_components must be 'auto' or an integer between 1 and 200, got 'four'"),
        (5, 56, "encoder 'gmr': max_iter must be an integer between 1 and 1000000, got 0"),
    ]


def test_hyperparameter_types_follow_the_constructor(check, tmp_path):
    make_skill(tmp_path / "pick", encoder="tpgmm")
    found = located(check('task t\nskill pick {\n    path: "pick"\n    hyperparameters: { exact_endpoints: 3 }\n}\n'
                          "tree { skill pick(goal = tcp()) }\n"))
    assert [(line, message) for line, _, message in found] == [
        (4, "hyperparameter 'exact_endpoints' of encoder 'tpgmm' must be true or false, got 3")]


def test_valid_hyperparameters_from_parameters_pass(tmp_path):
    make_skill(tmp_path / "pick")
    path = tmp_path / "t.task"
    path.write_text('task t\nparam k: number = 4\nskill pick { path: "pick"\n'
                    '  hyperparameters: { n_components: k, init: "kmeans" } }\n'
                    "tree { skill pick(goal = tcp()) }\n")
    load_task(path)
