"""Dimensions of number expressions: a length where a duration is expected is an error, wherever it comes from.

Units carry a dimension (``m`` a length, ``deg`` an angle, ``s`` a time, ``N`` a force). An expression's
dimension follows from its literals and from the parameters it names (a parameter has the dimension of its
default, or of its command-line value): ``settle`` with ``--param settle=2 m`` is a length, and
``wait(settle)`` is then refused. A number without a unit, or an expression mixing dimensions in ways not
followed here, has no known dimension and is accepted anywhere.
"""

from __future__ import annotations

from collections.abc import Mapping

from skilldsl.lang import ast

DIMENSIONS = {"m": "length", "cm": "length", "mm": "length", "deg": "angle", "rad": "angle",
              "s": "time", "ms": "time", "N": "force"}
#: units of each dimension, for hints
UNITS_OF = {"length": "m, cm or mm", "angle": "deg or rad", "time": "s or ms", "force": "N"}


def dimension(expr: ast.Expr | None, dims: Mapping[str, str]) -> str | None:
    """The dimension of a number expression (see the module docstring), or None when not known."""
    if isinstance(expr, ast.Number):
        return DIMENSIONS.get(expr.unit) if expr.unit else None
    if isinstance(expr, ast.Name):
        return dims.get(expr.name)
    if isinstance(expr, ast.Unary) and expr.op == "-":
        return dimension(expr.operand, dims)
    if isinstance(expr, ast.Binary) and expr.op in ("+", "-"):
        return dimension(expr.left, dims) or dimension(expr.right, dims)
    if isinstance(expr, ast.Binary) and expr.op in ("*", "/"):
        left, right = dimension(expr.left, dims), dimension(expr.right, dims)
        if expr.op == "*" and (left is None) != (right is None):
            return left or right
        if expr.op == "/" and right is None:
            return left
    return None


def parameter_dimensions(params, dims: Mapping[str, str] | None = None) -> dict[str, str]:
    """Parameter name -> the dimension of its default (in declaration order: defaults may use earlier ones)."""
    out = dict(dims or {})
    for param in params:
        found = dimension(param.default, out) if param.type == "number" else None
        if found is not None:
            out[param.name] = found
        else:
            out.pop(param.name, None)
    return out


def describe(expr: ast.Expr, dims: Mapping[str, str]) -> str:
    """What makes ``expr`` have its dimension, for messages: ``settle`` -> "'settle' is a length"."""
    found = a(dimension(expr, dims))
    return f"'{expr.name}' is {found}" if isinstance(expr, ast.Name) else f"it is {found}"


def a(dimension_name: str) -> str:
    """``a length``, ``an angle``."""
    return f"{'an' if dimension_name[0] in 'aeiou' else 'a'} {dimension_name}"
