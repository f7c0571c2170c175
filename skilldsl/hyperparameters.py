"""Declared parameters of the estimators (encoders, the BLS): name, accepted types, default and range.

A :class:`Param` is plain data, so the tables built from it (:mod:`skilldsl.encoders.params`,
:mod:`skilldsl.learning.params`) load without numpy: ``skilldsl check`` validates hyperparameters and
per-call parameters from them, and the estimators check their own settings with the same :func:`check`::

    >>> check("gmr", Param("max_iter", ("int",), 300, low=1), 0)
    Traceback (most recent call last):
    ...
    skilldsl.errors.UserError: encoder 'gmr': max_iter must be an integer >= 1, got 0

Types are named as in annotations: ``int`` (integers), ``float`` (any real number), ``str``, ``bool``
(never a number), ``list`` (a list or tuple) and ``None``. Bounds apply to a number, or to each item of a
list; ``choices`` to a string.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass
from typing import Any

from skilldsl.errors import UserError

_TYPE_NAMES = {"bool": "true or false", "int": "an integer", "float": "a number", "str": "a string",
               "list": "a list", "None": "null"}


@dataclass(frozen=True)
class Param:
    """One parameter: ``kinds`` it accepts (type names above), ``default``, and the closed range
    [``low``, ``high``] (``open_low``/``open_high`` exclude an end) or the string ``choices``; ``size``: how
    many items a list must have (any number when None)."""

    name: str
    kinds: tuple[str, ...]
    default: Any = None
    low: float | None = None
    high: float | None = None
    open_low: bool = False
    open_high: bool = False
    choices: tuple[str, ...] = ()
    size: int | None = None

    def describe(self) -> str:
        """What a valid value is, in words ("an integer between 1 and 200", "'phase' or 'kmeans'")."""
        choices = ", ".join(map(repr, self.choices))
        words = [choices if len(self.choices) == 1 else f"one of {choices}"] if self.choices else []
        for kind in self.kinds:
            if kind == "str" and self.choices:
                continue
            words.append(self._describe_kind(kind))
        return " or ".join(words)

    def _describe_kind(self, kind: str) -> str:
        if kind == "list" and self.size and self.low is None and self.high is None:
            return f"a list of {self.size} numbers"
        if kind not in ("int", "float", "list") or (self.low is None and self.high is None):
            return _TYPE_NAMES[kind]
        noun = {"int": "integer", "float": "number",
                "list": f"list of {self.size} numbers" if self.size else "list of numbers"}[kind]
        if self.low == 0 and self.open_low and self.high is None and kind != "list":
            return f"a positive {noun}"
        return f"{'an' if kind == 'int' else 'a'} {noun} {self._range()}"

    def _range(self) -> str:
        low, high = _number(self.low), _number(self.high)
        if self.low is not None and self.high is not None:
            if not (self.open_low or self.open_high):
                return f"between {low} and {high}"
            return f"in {'(' if self.open_low else '['}{low}, {high}{')' if self.open_high else ']'}"
        if self.low is not None:
            return f"{'>' if self.open_low else '>='} {low}"
        return f"{'<' if self.open_high else '<='} {high}"

    def within(self, number) -> bool:
        """True when the real ``number`` is finite and inside the range."""
        if not math.isfinite(number):
            return False
        if self.low is not None and (number <= self.low if self.open_low else number < self.low):
            return False
        return self.high is None or (number < self.high if self.open_high else number <= self.high)


def check(owner: str, param: Param, value: Any, what: str = "encoder") -> None:
    """Raise UserError unless ``value`` is one of ``param``'s kinds and inside its range or choices.

    ``owner`` names the estimator in the message (``encoder 'gmr'``; ``what`` is "BLS" for the policy
    network); without an owner the message names the parameter alone (a per-call parameter).
    """
    kind = next((kind for kind in param.kinds if is_kind(value, kind)), None)
    if kind is None:
        subject = f"hyperparameter {param.name!r} of {what} {owner!r}" if owner else param.name
        raise UserError(f"{subject} must be {param.describe()}, got {value!r}")
    numbers_ = list(value) if kind == "list" else [value] if kind in ("int", "float") else []
    bounded = param.low is not None or param.high is not None
    if (kind == "str" and param.choices and value not in param.choices) or \
            (kind == "list" and param.size is not None and len(value) != param.size) or \
            (bounded and not all(is_kind(n, "float") and param.within(n) for n in numbers_)):
        subject = f"{what} {owner!r}: {param.name}" if owner else param.name
        raise UserError(f"{subject} must be {param.describe()}, got {value!r}")


def _number(bound: float | None) -> str:
    """A bound as written: whole numbers without exponent (1000000), others as %g (0.0001)."""
    if bound is None:
        return ""
    return str(int(bound)) if float(bound).is_integer() and abs(bound) < 1e15 else f"{bound:g}"


def is_kind(value: Any, kind: str) -> bool:
    """Whether ``value`` is of the type named ``kind`` (booleans are never numbers)."""
    if kind == "None":
        return value is None
    if kind == "bool":
        return isinstance(value, bool) or type(value).__name__ == "bool_"  # numpy's bool
    if isinstance(value, bool):
        return False
    checks = {"int": numbers.Integral, "float": numbers.Real, "str": str, "list": (list, tuple)}
    return isinstance(value, checks[kind])


def by_name(params: tuple[Param, ...]) -> dict[str, Param]:
    return {param.name: param for param in params}
