"""The typed expression sub-language: parsing (never Python eval) and type checking.

Types: ``number``, ``vector``, ``pose``, ``marker``, ``string``, ``bool`` (plus ``list`` for hyperparameter
values and ``any`` for blackboard reads, whose type is known only at run time)::

    pose(box).offset(0.20, 0.08, -0.06)            # pose: offset along the tag's own axes [m]
    pose(box).offset_world(0, 0, 0.10)             # pose: offset along the world axes [m]
    pose(box).offset(0, 0.02, 0).rotate(z, -120 deg)
    near(tcp(), pose(box), 1 cm, 10 deg) and not holding()
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

from lark.exceptions import UnexpectedInput, VisitError

from skilldsl.errors import UserError
from skilldsl.lang import ast
from skilldsl.lang.errors import Reporter
from skilldsl.lang.syntax import MAX_NESTING, ExpressionTransformer, Positions, parser
from skilldsl.lang.units import DIMENSIONS, UNITS_OF, a, describe, dimension

ANY = "any"
AXES = ("x", "y", "z")


def parse_expression(text: str, reporter: Reporter, span: ast.Span | None = None) -> ast.Expr | None:
    """Parse one expression; ``span`` is where ``text`` starts in its file. None (and a diagnostic) if bad."""
    positions = Positions(span.path if span else "<expr>", span.line if span else 1, span.column if span else 1)
    from skilldsl.lang.brackets import match_brackets
    from skilldsl.lang.syntax import literal_error, syntax_diagnostic

    brackets = match_brackets(text, MAX_NESTING)
    if brackets.too_deep is not None:
        line, column = positions._at(*brackets.too_deep)
        reporter.error(f"expression nested deeper than {MAX_NESTING} levels", ast.Span(positions.path, line, column))
        return None
    for message, line, column in brackets.errors:  # at the opener, not where the text ends
        reporter.error(message, ast.Span(positions.path, *positions._at(line, column)))
    if brackets.errors:
        return None
    try:
        tree = parser().parse(text, start="expr")
        return ExpressionTransformer(positions).transform(tree)
    except UnexpectedInput as error:
        d = syntax_diagnostic(error, positions, text)
        reporter.error(d.message, d.span, d.hint)
    except (RecursionError, VisitError) as error:
        if literal_error(error) is not None:
            reporter.error(literal_error(error).message, literal_error(error).span or span)
            return None
        if isinstance(error, VisitError) and not isinstance(error.orig_exc, RecursionError):
            raise
        reporter.error("expression too deeply nested", span)
    return None


# ---------------------------------------------------------------------------------------- signatures


@dataclass(frozen=True)
class Signature:
    """Argument types (each a type name or ``a|b`` alternatives) and the result type of a function."""

    params: tuple[str, ...]
    result: str


#: Built-in functions; several signatures per name are overloads.
FUNCTIONS: dict[str, tuple[Signature, ...]] = {
    "pose": (
        Signature(("marker",), "pose"),
        Signature(("vector",), "pose"),
        Signature(("vector", "vector"), "pose"),
    ),
    "tcp": (Signature((), "pose"),),
    "force": (Signature((), "vector"),),
    "torque": (Signature((), "vector"),),
    "norm": (Signature(("vector",), "number"),),
    "distance": (Signature(("pose|vector", "pose|vector"), "number"),),
    "abs": (Signature(("number",), "number"),),
    "min": (Signature(("number", "number"), "number"), Signature(("vector", "vector"), "vector")),
    "max": (Signature(("number", "number"), "number"), Signature(("vector", "vector"), "vector")),
    "clip": (Signature(("number", "number", "number"), "number"), Signature(("vector", "number", "number"), "vector")),
    "clip_norm": (Signature(("vector", "number"), "vector"),),
    "spiral": (Signature(("number", "number", "number"), "vector"),
               Signature(("number", "number", "number", "vector"), "vector")),
    "marker_visible": (Signature(("marker",), "bool"),),
    "holding": (Signature((), "bool"),),
    "near": (Signature(("pose", "pose", "number", "number"), "bool"),),
    "force_above": (Signature(("number",), "bool"),),
    "particles_in": (Signature(("pose", "vector"), "number"),),
    "tilt": (Signature(("marker",), "number"),),
    "held_tilt": (Signature((), "number"),),
    "held_offset": (Signature((), "vector"),),
    "contact": (Signature(("number",), "bool"),),
}
#: Functions that read the world (they need a robot) rather than computing a value.
PREDICATES = ("marker_visible", "holding", "near", "force_above", "particles_in", "tilt", "held_tilt", "held_offset",
              "contact")

METHODS: dict[tuple[str, str], tuple[Signature, ...]] = {
    ("pose", "offset"): (Signature(("number", "number", "number"), "pose"), Signature(("vector",), "pose")),
    ("pose", "offset_world"): (
        Signature(("number", "number", "number"), "pose"),
        Signature(("vector",), "pose"),
    ),
    ("pose", "rotate"): (Signature(("axis", "number"), "pose"),),
    ("pose", "rotate_world"): (Signature(("axis", "number"), "pose"),),
}
ATTRIBUTES: dict[tuple[str, str], str] = {
    ("pose", "position"): "vector",
    **{("pose", a): "number" for a in AXES},
    **{("vector", a): "number" for a in AXES},
}


#: Dimension of literal arguments: (function, index) -> (allowed units, whether a unit is required).
_LENGTH, _ANGLE = ("m", "cm", "mm"), ("deg", "rad")
LITERAL_UNITS: dict[tuple[str, int], tuple[tuple[str, ...], bool]] = {
    ("near", 2): (_LENGTH, False),
    ("near", 3): (_ANGLE, True),
    ("contact", 0): (("N",), False),
    (".rotate", 1): (_ANGLE, True),
    (".rotate_world", 1): (_ANGLE, True),
    **{(f".{m}", i): (_LENGTH, False) for m in ("offset", "offset_world") for i in range(3)},
}


def _accepts(param: str, actual: str) -> bool:
    return actual == ANY or actual in param.split("|")


# ------------------------------------------------------------------------------------- type checking


@dataclass
class Scope:
    """What names mean where an expression is checked: parameter types, marker names, user predicates
    (name -> argument types) and, inside subtrees, the subtree's own parameters (which shadow the task's)."""

    params: Mapping[str, str] = field(default_factory=dict)
    markers: frozenset[str] = frozenset()
    predicates: Mapping[str, tuple[str, ...]] = field(default_factory=dict)
    #: default expressions of the parameters whose value is known before the run (for constant folding)
    defaults: Mapping[str, ast.Expr | None] = field(default_factory=dict)
    #: False when an ``import`` failed: unknown predicates are then not reported (it may have defined them)
    registry_complete: bool = True
    #: parameter name -> dimension (length, angle, time, force) of its value, see :mod:`skilldsl.lang.units`
    dimensions: Mapping[str, str] = field(default_factory=dict)
    #: blackboard entry -> its declared type (the task's ``blackboard`` block, a subtree's ports); others: any
    entries: Mapping[str, str] = field(default_factory=dict)

    def names(self) -> list[str]:
        return [*self.params, *self.markers]


class TypeChecker:
    """Infers the type of an expression and reports every type error with its span."""

    def __init__(self, scope: Scope, reporter: Reporter):
        self.scope, self.reporter = scope, reporter

    def check(self, expr: ast.Expr, expected: str | None = None, what: str = "expression") -> str:
        """The type of ``expr``; reports when it is not ``expected`` (``a|b`` alternatives allowed)."""
        actual = self.infer(expr)
        if expected and actual is not None and not _accepts(expected, actual):
            self.reporter.error(f"{what} must be a {_pretty(expected)}, not a {actual}", expr.span)
        return actual

    def infer(self, expr: ast.Expr) -> str | None:
        """The type of ``expr``, or None when an error in it was reported already."""
        method: Callable = getattr(self, "_" + type(expr).__name__.lower(), None)
        if method is None:
            self.reporter.error(f"not an expression: {type(expr).__name__}", expr.span)
            return None
        return method(expr)

    def _number(self, e: ast.Number) -> str:
        if e.unit is not None and e.unit not in ast.UNITS:
            self.reporter.error(f"unknown unit '{e.unit}'", e.span)
        return "number"

    def _string(self, e) -> str:
        return "string"

    def _bool(self, e) -> str:
        return "bool"

    def _blackboard(self, e) -> str:
        return self.scope.entries.get(e.name, ANY)

    def _name(self, e: ast.Name) -> str | None:
        if e.name in self.scope.params:
            return self.scope.params[e.name]
        if e.name in self.scope.markers:
            return "marker"
        self.reporter.unknown("parameter or marker", e.name, e.span, self.scope.names())
        return None

    def _vector(self, e: ast.Vector) -> str:
        if len(e.items) != 3:
            self.reporter.error(f"a vector has 3 components, not {len(e.items)}", e.span)
        for item in e.items:
            self.check(item, "number", "a vector component")
        return "vector"

    def _listexpr(self, e: ast.ListExpr) -> str:
        for item in e.items:
            self.infer(item)
        return "list"

    def _unary(self, e: ast.Unary) -> str | None:
        operand = self.infer(e.operand)
        if operand is None:
            return None
        if e.op == "not":
            return self._expect(e.operand, operand, "bool", "the operand of 'not'")
        if operand in ("number", "vector", ANY):
            return operand
        self.reporter.error(f"cannot negate a {operand}", e.span)
        return None

    def _binary(self, e: ast.Binary) -> str | None:
        left, right = self.infer(e.left), self.infer(e.right)
        if left is None or right is None:
            return None
        if e.op in ("and", "or"):
            self._expect(e.left, left, "bool", f"the operands of '{e.op}'")
            self._expect(e.right, right, "bool", f"the operands of '{e.op}'")
            return "bool"
        if e.op in ("==", "!="):
            if ANY not in (left, right) and left != right:
                self.reporter.error(f"cannot compare a {left} with a {right}", e.span)
            return "bool"
        if e.op in ("<", "<=", ">", ">="):
            self._expect(e.left, left, "number", f"the operands of '{e.op}'")
            self._expect(e.right, right, "number", f"the operands of '{e.op}'")
            return "bool"
        result = _arithmetic(e.op, left, right)
        if result is None:
            self.reporter.error(f"unsupported operands for '{e.op}': {left} and {right}", e.span)
        elif e.op == "/":
            self._division(e)
        return result

    def _division(self, e: ast.Binary) -> None:
        """Report a division by a constant zero (the run would refuse it)."""
        import numpy as np

        from skilldsl.lang.constants import NotConstant, constant_value

        try:
            divisor = constant_value(e.right, self.scope.defaults)
        except NotConstant:
            return
        except UserError:
            return  # the divisor's own error is reported where it is
        if np.any(np.asarray(divisor, dtype=float) == 0):
            self.reporter.error("division by zero", e.span)

    def _conditional(self, e: ast.Conditional) -> str | None:
        condition, then, otherwise = self.infer(e.condition), self.infer(e.then), self.infer(e.otherwise)
        if condition is not None:
            self._expect(e.condition, condition, "bool", "the condition of 'if'")
        if then is None or otherwise is None:
            return then or otherwise
        if ANY in (then, otherwise):
            return otherwise if then == ANY else then
        if then != otherwise:
            self.reporter.error(f"both values of 'if ... else' must have one type, not a {then} and a {otherwise}",
                                e.span)
        return then

    def _expect(self, expr, actual: str, expected: str, what: str) -> str:
        if not _accepts(expected, actual):
            self.reporter.error(f"{what} must be a {expected}, not a {actual}", expr.span)
        return expected

    def _call(self, e: ast.Call) -> str | None:
        if e.function in FUNCTIONS:
            return self._overload(e, e.function, FUNCTIONS[e.function], e.args)
        if e.function in self.scope.predicates:
            signature = Signature(tuple(self.scope.predicates[e.function]), "bool")
            return self._overload(e, e.function, (signature,), e.args)
        if self.scope.registry_complete:
            self.reporter.unknown("function or predicate", e.function, e.span, [*FUNCTIONS, *self.scope.predicates])
        for arg in e.args:
            self.infer(arg)
        return None

    def _method(self, e: ast.Method) -> str | None:
        receiver = self.infer(e.receiver)
        if receiver is None:  # already reported: still check the arguments against any method of that name
            signatures = [s for (t, m), sigs in METHODS.items() if m == e.method for s in sigs]
            if signatures:
                self._overload(e, f".{e.method}", signatures, e.args)
            return None
        receiver = "pose" if receiver == ANY else receiver
        signatures = METHODS.get((receiver, e.method))
        if signatures is None:
            names = [m for (t, m) in METHODS if t == receiver]
            if names:
                self.reporter.unknown(f"method of a {receiver}", e.method, e.span, names)
            else:
                self.reporter.error(f"a {receiver} has no method '{e.method}'", e.span)
            return None
        return self._overload(e, f".{e.method}", signatures, e.args)

    def _attribute(self, e: ast.Attribute) -> str | None:
        receiver = self.infer(e.receiver)
        if receiver is None:
            return None
        if receiver == ANY:
            return ANY
        result = ATTRIBUTES.get((receiver, e.name))
        if result is None:
            names = [a for (t, a) in ATTRIBUTES if t == receiver]
            if names:
                self.reporter.unknown(f"attribute of a {receiver}", e.name, e.span, names)
            else:
                self.reporter.error(f"a {receiver} has no attribute '{e.name}'", e.span)
        return result

    def _overload(self, e, name: str, signatures, args) -> str | None:
        arities = sorted({len(s.params) for s in signatures})
        if len(args) not in arities:
            counts = " or ".join(str(a) for a in arities)
            self.reporter.error(f"{name}() takes {counts} argument{'s' if arities != [1] else ''}, "
                                f"not {len(args)}", e.span)
            for arg in args:
                self._arg_type(arg, None)
            return None
        self._literal_units(name, args)
        candidates = [s for s in signatures if len(s.params) == len(args)]
        types = [self._arg_type(arg, candidates[0].params[i] if len(candidates) == 1 else None)
                 for i, arg in enumerate(args)]
        if any(t is None for t in types):
            return candidates[0].result if len(candidates) == 1 else None
        for signature in candidates:
            if all(_accepts(p, t) for p, t in zip(signature.params, types, strict=True)):
                return signature.result
        if len(candidates) == 1:
            for arg, param, actual in zip(args, candidates[0].params, types, strict=True):
                if not _accepts(param, actual):
                    self.reporter.error(f"argument of {name}() must be a {_pretty(param)}, not a {actual}",
                                        arg.span)
        else:
            options = "; ".join(f"({', '.join(s.params)})" for s in candidates)
            self.reporter.error(f"{name}() accepts {options}, not ({', '.join(types)})", e.span)
        return candidates[0].result

    def _literal_units(self, name: str, args) -> None:
        for index, arg in enumerate(args):
            rule = LITERAL_UNITS.get((name, index))
            if rule is None:
                continue
            if not isinstance(arg, ast.Number):
                self.check_dimension(arg, DIMENSIONS[rule[0][0]], f"argument {index + 1} of {name}()")
                continue
            units, required = rule
            if arg.unit is None and required:
                self.reporter.error(f"the angle given to {name}() needs a unit", arg.span,
                                    f"write {arg.value} deg (or rad)")
            elif arg.unit is not None and arg.unit not in units:
                self.reporter.error(f"argument {index + 1} of {name}() takes {' or '.join(units)}, not {arg.unit}",
                                    arg.span)

    def check_dimension(self, expr: ast.Expr, expected: str, what: str) -> None:
        """Report ``expr`` when its dimension is known and not ``expected`` (a length given as a time)."""
        found = dimension(expr, self.scope.dimensions)
        if found is not None and found != expected:
            self.reporter.error(f"{what} is {a(expected)}, but "
                                f"{describe(expr, self.scope.dimensions)}", expr.span, f"use {UNITS_OF[expected]}")

    def _arg_type(self, arg: ast.Expr, param: str | None) -> str | None:
        if param == "axis" or (param is None and isinstance(arg, ast.Name) and arg.name in AXES
                               and arg.name not in self.scope.params):
            if isinstance(arg, ast.Name) and arg.name in AXES and arg.name not in self.scope.params:
                return "axis"
            actual = self.infer(arg)
            if actual is not None and not _accepts("vector", actual):
                self.reporter.error(f"a rotation axis is x, y, z or a vector, not a {actual}", arg.span)
                return None
            return None if actual is None else "axis"
        return self.infer(arg)


def _arithmetic(op: str, left: str, right: str) -> str | None:
    if ANY in (left, right):
        other = right if left == ANY else left
        if op in "*/" and other == "number":  # a number scales a number or a vector
            return ANY
        return other if other in ("number", "vector") else ANY
    if left == right == "number":
        return "number"
    if op in "+-" and left == right == "vector":
        return "vector"
    if op == "*" and {left, right} == {"vector", "number"}:
        return "vector"
    if op == "/" and (left, right) == ("vector", "number"):
        return "vector"
    return None


def _pretty(expected: str) -> str:
    return " or ".join(expected.split("|"))
