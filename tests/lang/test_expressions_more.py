"""The conditional expression, min / max / clip, and several assignments in one set (issue 12)."""

from __future__ import annotations

import numpy as np
import pytest
from lang_helpers import parse

from skilldsl import api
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
