"""The conditional expression, min / max / clip / clip_norm, the spiral, and several assignments in one set."""

from __future__ import annotations

import re

import numpy as np
import pytest
from lang_helpers import parse

from skilldsl import api
from skilldsl.geometry import spiral_points
from skilldsl.lang import ast
from skilldsl.lang.errors import Reporter
from skilldsl.lang.evaluate import EvaluationError, evaluate
from skilldsl.lang.expressions import parse_expression
from skilldsl.lang.format import format_expr, to_task, to_yaml
from skilldsl.robot.kinematic import KinematicRobot


class Env:
    def param(self, name):
        return {"fast": True, "k": 3.0}[name]

    def blackboard(self, name):
        return {"dx": 0.3, "v": np.array([0.2, -0.2, 0.01])}[name]


def value(text):
    reporter = Reporter()
    expr = parse_expression(text, reporter)
    assert not reporter.diagnostics, reporter.diagnostics
    return evaluate(expr, Env())


@pytest.mark.parametrize("text, expected", [
    ("1 if fast else 2", 1.0),
    ("1 if not fast else 2 if k > 2 else 3", 2.0),
    ("(1 if fast else 2) + 10", 11.0),
    ("min(bb.dx, 0.1)", 0.1),
    ("max(-k, -1)", -1.0),
    ("clip(bb.dx, -0.05, 0.05)", 0.05),
    ("clip(-bb.dx, -0.05, 0.05)", -0.05),
    ("clip(0.01, -0.05, 0.05)", 0.01),
])
def test_values(text, expected):
    assert value(text) == pytest.approx(expected)


def test_vectors_are_bounded_component_by_component():
    np.testing.assert_allclose(value("clip(bb.v, -0.05, 0.05)"), [0.05, -0.05, 0.01])
    np.testing.assert_allclose(value("min(bb.v, (0, 0, 0))"), [0.0, -0.2, 0.0])


def test_clip_norm_shortens_a_vector_to_the_bound_and_keeps_its_direction():
    v = np.array([0.2, -0.2, 0.01])
    np.testing.assert_allclose(value("clip_norm(bb.v, 0.1)"), 0.1 * v / np.linalg.norm(v))
    np.testing.assert_array_equal(value("clip_norm(bb.v, 1)"), v)          # shorter than the bound: unchanged
    np.testing.assert_array_equal(value("clip_norm(bb.v, 0)"), [0, 0, 0])
    assert np.linalg.norm(value("(1, 1, 0) + clip_norm(bb.v - (1, 1, 0), 0.5)") - [1, 1, 0]) == pytest.approx(0.5)


def test_spiral_points_are_the_blind_searchs_and_step_apart_along_a_growing_radius():
    points = np.array([value(f"spiral({k}, 1 mm, 0.9 mm)") for k in range(40)])
    np.testing.assert_allclose(points[:, :2], spiral_points(0.001, 0.0009, 1.0)[:40], atol=0)
    assert np.all(points[:, 2] == 0) and np.all(points[0] == 0)
    steps = np.linalg.norm(np.diff(points, axis=0), axis=1)
    assert np.all(np.abs(steps - 0.0009) < 0.00004)                       # about a step apart
    radius = np.linalg.norm(points, axis=1)
    assert np.all(np.diff(radius) > 0)
    # the radius after a turn grows by the pitch: points per turn, then about 1 mm further out
    angle = np.unwrap(np.arctan2(points[1:, 1], points[1:, 0]))
    turn = np.searchsorted(angle - angle[0], 2 * np.pi)
    assert radius[1 + turn] - radius[1] == pytest.approx(0.001, abs=2e-4)


@pytest.mark.parametrize("text, message", [
    ("clip_norm(bb.v, -1)", "clip_norm() needs a bound >= 0"),
    ("spiral(-1, 1 mm, 1 mm)", "spiral() needs a point index 0, 1, 2, ..., got -1"),
    ("spiral(1.5, 1 mm, 1 mm)", "needs a point index"),
    ("spiral(2, 0, 1 mm)", "needs a pitch and a step > 0"),
    ("spiral(1e9, 1 mm, 1 mm)", "at most 100000 points"),
])
def test_bad_clip_norm_and_spiral_arguments_are_evaluation_errors(text, message):
    with pytest.raises(EvaluationError, match=re.escape(message)):
        value(text)


def test_only_the_chosen_branch_is_evaluated():
    assert value("1 if fast else 1 / bb.missing") == 1.0


def test_reversed_clip_bounds_are_an_evaluation_error():
    with pytest.raises(EvaluationError, match="reversed"):
        value("clip(bb.dx, 1, -1)")


@pytest.mark.parametrize("text", ["a if b else c", "(a if b else c) + 1", "a if (b if c else d) else e",
                                  "a if b else c if d else e", "-(a if b else c)", "(a if b else c).x",
                                  "a or b if c or d else e"])
def test_printing_keeps_the_structure(text):
    reporter = Reporter()
    expr = parse_expression(text, reporter)
    assert format_expr(expr) == text and parse_expression(format_expr(expr), reporter) == expr


@pytest.mark.parametrize("body, message", [
    ('condition (1 if true else "a") == 1',
     "both values of 'if ... else' must have one type, not a number and a string"),
    ("condition (1 if 2 else 3) == 1", "the condition of 'if' must be a bool, not a number"),
    ("condition clip(1, 2) > 0", "clip() takes 3 arguments, not 2"),
    ("condition min(1, (1, 2, 3)) > 0", "min() accepts (number, number); (vector, vector), not (number, vector)"),
])
def test_type_errors(check, body, message):
    assert [d.message for d in check(f"task t\ntree {{ {body} }}\n")] == [message]


SCRIPT = """task t

tree {
    sequence memory {
        set bb.a = 1, bb.b = bb.a + 2, bb.c = bb.b * 2 if bb.b > 2 else 0
        condition bb.c == 6
    }
}
"""


def test_several_assignments_in_order_in_both_syntaxes(tmp_path):
    task = parse(SCRIPT)
    node = task.tree.children[0]
    assert node.key == "a" and [o.name for o in node.more] == ["b", "c"]
    assert parse(to_yaml(task), "yaml") == task and to_task(task) == SCRIPT
    assert "set:\n      a: 1\n      b: bb.a + 2" in to_yaml(task)
    path = tmp_path / "t.task"
    path.write_text(SCRIPT)
    result = api.run_task(api.compile(api.load_task(path)), robot=KinematicRobot())
    assert result.status == "SUCCESS" and result.outcomes[0].message == "a = 1, b = 3.0, c = 6.0"


def test_a_failing_assignment_keeps_the_writes_before_it(tmp_path):
    path = tmp_path / "t.task"
    path.write_text("task t\ntree { sequence memory {\n  set bb.z = 0\n  set bb.a = 1, bb.b = 1 / bb.z\n} }\n")
    result = api.run_task(api.compile(api.load_task(path)), robot=KinematicRobot())
    assert result.status == "FAILURE" and result.outcomes[-1].message.endswith("4:24: division by zero")
    assert isinstance(parse("task t\ntree { set bb.a = 1, bb.b = 2 }\n").tree, ast.SetBlackboard)
