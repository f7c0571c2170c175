"""Units are checked against use, for literals, parameters and command-line values alike (issue 12)."""

from __future__ import annotations

import pytest

from skilldsl.errors import UserError
from skilldsl.lang import ast
from skilldsl.lang.errors import TaskError
from skilldsl.lang.loader import apply_overrides, load_task
from skilldsl.lang.units import dimension, parameter_dimensions

TASK = """task t
param settle: number = 1 s
param lift: number = 10 cm
param tilt: number = 30 deg
tree { sequence memory {
    wait(settle)
    condition near(tcp(), tcp().offset_world(0, 0, lift).rotate(z, tilt), lift, tilt)
} }
"""


def located(diagnostics):
    return [(d.span.line, d.span.column, d.message) for d in diagnostics]


def test_dimensions_follow_literals_parameters_and_arithmetic():
    dims = parameter_dimensions([ast.Param("a", "number", ast.Number(2, "cm")),
                                 ast.Param("b", "number", ast.Binary("*", ast.Name("a"), ast.Number(2))),
                                 ast.Param("c", "number", ast.Number(3))])
    assert dims == {"a": "length", "b": "length"}
    assert dimension(ast.Unary("-", ast.Name("b")), dims) == "length"
    assert dimension(ast.Binary("/", ast.Name("a"), ast.Name("a")), dims) is None  # a ratio: no dimension
    assert dimension(ast.Name("c"), dims) is None


def test_a_parameter_of_the_wrong_dimension_is_reported_where_it_is_used(check):
    text = TASK.replace("wait(settle)", "wait(lift)\n    timeout(tilt * 2) { condition true }").replace(
        "rotate(z, tilt), lift, tilt)", "rotate(z, lift), tilt, lift)")
    found = located(check(text))
    assert found == [
        (6, 10, "the duration of wait is a time, but 'lift' is a length"),
        (7, 13, "the timeout is a time, but it is an angle"),
        (8, 68, "argument 2 of .rotate() is an angle, but 'lift' is a length"),
        (8, 75, "argument 3 of near() is a length, but 'tilt' is an angle"),
        (8, 81, "argument 4 of near() is an angle, but 'lift' is a length"),
    ]


def test_parameters_of_the_right_dimension_pass(tmp_path):
    path = tmp_path / "t.task"
    path.write_text(TASK)
    load_task(path)


def test_a_command_line_value_must_keep_the_dimension_of_the_default(tmp_path):
    path = tmp_path / "t.task"
    path.write_text(TASK)
    task = load_task(path)
    with pytest.raises(UserError, match=r"--param lift: 5 deg is an angle, but 'lift' is a length \(default 10 cm\)"):
        apply_overrides(task, ["lift=5 deg"])
    assert apply_overrides(task, ["lift=5 mm", "settle=0.5"]).param("lift").default == ast.Number(5, "mm")


def test_a_command_line_value_is_checked_against_its_use(tmp_path):
    path = tmp_path / "t.task"
    path.write_text("task t\nparam settle: number\ntree { wait(settle) }\n")
    task = load_task(path)
    with pytest.raises(TaskError) as info:
        apply_overrides(task, ["settle=2 m"])
    assert located(info.value.diagnostics) == [(3, 13, "the duration of wait is a time, but 'settle' is a length")]
    apply_overrides(task, ["settle=2 s"])
