"""Constant folding for validation: the value of an expression known from literals and parameter defaults.

``skilldsl check`` uses it to refuse before the run what the compiler or the first tick would refuse:
``retry(n)`` with ``param n: number = 2.5``, ``1 / 0``, a hyperparameter of the wrong value. Anything that
needs the robot, perception, the blackboard, or a subtree argument is not constant (:class:`NotConstant`);
evaluation errors (division by zero) propagate as :class:`~skilldsl.lang.evaluate.EvaluationError`.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from skilldsl.lang import ast

#: what :func:`literal` returns for an expression that is not a literal
NOT_LITERAL = object()


class NotConstant(Exception):
    """The expression needs something only the run knows."""


class _ConstantEnvironment:
    """An evaluation environment that knows parameter defaults and nothing of the world."""

    def __init__(self, defaults: Mapping[str, ast.Expr | None]):
        self.defaults = defaults
        self._evaluating: set[str] = set()

    def param(self, name: str) -> Any:
        if name not in self.defaults:
            raise KeyError(name)  # a marker: evaluates to its name
        default = self.defaults[name]
        if default is None or name in self._evaluating:
            raise NotConstant(name)
        from skilldsl.lang.evaluate import evaluate

        folded = literal(default)
        if folded is not NOT_LITERAL:  # as the compiler binds parameters: a whole number stays an int
            return folded
        self._evaluating.add(name)
        try:
            return evaluate(default, self)
        finally:
            self._evaluating.discard(name)

    def __getattr__(self, name: str):
        raise NotConstant(name)


def literal(expr: ast.Expr) -> Any:
    """The value of a literal expression (numbers in SI units; a whole number without a unit stays an int,
    as hyperparameters need), else :data:`NOT_LITERAL`."""
    if isinstance(expr, ast.Number):
        return expr.value if expr.unit is None and isinstance(expr.value, int) else expr.si
    if isinstance(expr, ast.String | ast.Bool):
        return expr.value
    if isinstance(expr, ast.Vector):
        items = [literal(item) for item in expr.items]
        if all(isinstance(item, int | float) and not isinstance(item, bool) for item in items):
            return np.array(items, dtype=float)
    if isinstance(expr, ast.ListExpr):
        items = [literal(item) for item in expr.items]
        if all(item is not NOT_LITERAL for item in items):
            return items
    return NOT_LITERAL


def constant_value(expr: ast.Expr, defaults: Mapping[str, ast.Expr | None]) -> Any:
    """The value of ``expr`` from literals and ``defaults`` (parameter name -> default expression, None
    when it has none). Raises :class:`NotConstant`, or EvaluationError for an expression that cannot be
    evaluated at all."""
    from skilldsl.lang.evaluate import evaluate

    folded = literal(expr)
    if folded is not NOT_LITERAL:
        return folded
    try:
        return evaluate(expr, _ConstantEnvironment(defaults))
    except (TypeError, ValueError, AttributeError, IndexError) as error:  # ill-typed: reported by the checker
        raise NotConstant(str(error)) from None
