"""Typed conversion of command-line parameter values (``--param name=value``) into expressions."""

from __future__ import annotations

from skilldsl.errors import UserError
from skilldsl.lang import ast
from skilldsl.lang.errors import Reporter
from skilldsl.lang.expressions import Scope, TypeChecker, parse_expression
from skilldsl.lang.units import UNITS_OF, a, dimension, parameter_dimensions

_TRUE, _FALSE = ("true", "yes", "on", "1"), ("false", "no", "off", "0")


def convert_override(param: ast.Param, text: str, task: ast.Task) -> ast.Expr:
    """The value ``text`` of parameter ``param`` as an expression of the parameter's type (UserError if not)."""
    where = f"--param {param.name}"
    kind = param.type
    if kind == "string":
        return ast.String(text)
    if kind == "bool":
        if text.lower() in _TRUE:
            return ast.Bool(True)
        if text.lower() in _FALSE:
            return ast.Bool(False)
        raise UserError(f"{where}: expected true or false, not {text!r}")
    if kind == "marker":
        return _marker(text, task, where)
    if kind in ("vector", "pose") and "," in text and not text.lstrip().startswith(("(", "pose")):
        text = f"({text})"
    if kind == "pose" and text.lstrip().startswith("("):
        text = f"pose({text})"
    expr = _parse(text, where)
    if kind == "number" and not isinstance(expr, ast.Number):
        raise UserError(f"{where}: expected a number (optionally with a unit such as 10 s), not {text!r}")
    if kind == "number":
        _same_dimension(param, expr, task, where)
    reporter = Reporter()
    markers = frozenset(m.name for m in task.markers)
    actual = TypeChecker(Scope({}, markers), reporter).check(expr, kind, where)
    if reporter.diagnostics:
        raise UserError(f"{where}: {reporter.diagnostics[0].message}")
    if actual is None:
        raise UserError(f"{where}: invalid value {text!r}")
    return expr


def _parse(text: str, where: str) -> ast.Expr:
    reporter = Reporter()
    expr = parse_expression(text, reporter)
    if expr is None:
        message = reporter.diagnostics[0].message if reporter.diagnostics else "invalid value"
        shown = text if len(text) <= 60 else f"{text[:40]}...{text[-10:]}"
        raise UserError(f"{where}: {message} in {shown!r}")
    return expr


def _marker(text: str, task: ast.Task, where: str) -> ast.Expr:
    if task.marker(text) is not None:
        return ast.Name(text)
    if text.isdigit():
        for marker in task.markers:
            if marker.marker_id == int(text):
                return ast.Name(marker.name)
    known = ", ".join(f"{m.name} (id {m.marker_id})" for m in task.markers) or "none"
    raise UserError(f"{where}: no marker {text!r}; declared markers: {known}")


def _same_dimension(param: ast.Param, value: ast.Number, task: ast.Task, where: str) -> None:
    """A value with a unit must have the dimension of the parameter's default (a length stays a length)."""
    declared = parameter_dimensions(task.params).get(param.name)
    given = dimension(value, {})
    if declared is not None and given is not None and given != declared:
        raise UserError(f"{where}: {format_value(value)} is {a(given)}, but "
                        f"'{param.name}' is {a(declared)} (default {format_value(param.default)}); use "
                        f"{UNITS_OF[declared]}")


def format_value(expr: ast.Expr) -> str:
    from skilldsl.lang.format import format_expr

    return format_expr(expr)
