"""Expressions, pre-conditions and post-actions as source text (the same in both syntaxes) and as YAML values.

Expressions are printed with the fewest parentheses that keep their structure: parsing
``format_expr(e)`` gives back ``e`` (spans aside).
"""

from __future__ import annotations

from skilldsl.lang import ast
from skilldsl.lang.syntax import quote

_BINARY_LEVEL = {op: level for level, ops in enumerate(ast.BINARY_PRECEDENCE, start=1) for op in ops}
_NOT, _COMPARE, _UNARY, _POSTFIX, _ATOM = 3, 4, 7, 8, 9
_BINARY_LEVEL = {op: (level + 1 if level >= 3 else level) for op, level in _BINARY_LEVEL.items()}
# levels: or 1, and 2, not 3, comparisons 4, + - 5, * / 6, unary minus 7, postfix 8, atoms 9


def _number(value) -> str:
    if isinstance(value, bool):
        raise ValueError("a bool is not a number")
    if isinstance(value, int):
        return str(value)
    text = repr(float(value))
    if text in ("inf", "-inf", "nan"):
        raise ValueError(f"cannot write the number {text} in a task file")
    return text


def _level(e: ast.Expr) -> int:
    if isinstance(e, ast.Conditional):
        return 0
    if isinstance(e, ast.Binary):
        return _BINARY_LEVEL[e.op]
    if isinstance(e, ast.Unary):
        return _NOT if e.op == "not" else _UNARY
    if isinstance(e, ast.Number) and _negative(e.value):
        return _UNARY
    if isinstance(e, ast.Method | ast.Attribute):
        return _POSTFIX
    return _ATOM


def _negative(value) -> bool:
    return str(value).startswith("-")


def format_expr(e: ast.Expr, short: bool = False, names: dict[str, str] | None = None) -> str:
    """Source text of expression ``e`` (the same in both syntaxes). ``short`` abbreviates it for a node's
    label (numbers to 6 significant digits, method arguments to ``...``); ``names`` replaces names by text
    known when compiling (a subtree's arguments: ``m`` -> ``box``)."""
    return _Printer(short, names or {}).text(e)


class _Printer:
    def __init__(self, short: bool, names: dict[str, str]):
        self.short, self.names = short, names

    def text(self, e: ast.Expr) -> str:
        text = self.text
        if isinstance(e, ast.Number):
            number = f"{e.value:g}" if self.short else _number(e.value)
            return number + (f" {e.unit}" if e.unit else "")
        if isinstance(e, ast.String):
            return quote(e.value)
        if isinstance(e, ast.Bool):
            return "true" if e.value else "false"
        if isinstance(e, ast.Name):
            return self.names.get(e.name, e.name)
        if isinstance(e, ast.Blackboard):
            return f"bb.{e.name}"
        if isinstance(e, ast.Vector):
            return "(" + ", ".join(text(i) for i in e.items) + ")"
        if isinstance(e, ast.ListExpr):
            return "[" + ", ".join(text(i) for i in e.items) + "]"
        if isinstance(e, ast.Call):
            return f"{e.function}(" + ", ".join(text(a) for a in e.args) + ")"
        if isinstance(e, ast.Method):
            args = "..." if self.short and e.args else ", ".join(text(a) for a in e.args)
            return f"{self.receiver(e.receiver)}.{e.method}({args})"
        if isinstance(e, ast.Attribute):
            return f"{self.receiver(e.receiver)}.{e.name}"
        if isinstance(e, ast.Unary):
            if e.op == "not":
                return "not " + self.wrap(e.operand, _NOT)
            operand = e.operand
            # "-3" would read back as the literal -3: keep an explicit negation of a literal in parentheses.
            if isinstance(operand, ast.Number) and not _negative(operand.value):
                return f"-({text(operand)})"
            return "-" + self.wrap(operand, _UNARY)
        if isinstance(e, ast.Conditional):  # the branches are or-expressions; else-branches chain
            return f"{self.wrap(e.then, 1)} if {self.wrap(e.condition, 1)} else {self.wrap(e.otherwise, 0)}"
        if isinstance(e, ast.Binary):
            level = _BINARY_LEVEL[e.op]
            left_min, right_min = (level, level + 1) if level != _COMPARE else (level + 1, level + 1)
            return f"{self.wrap(e.left, left_min)} {e.op} {self.wrap(e.right, right_min)}"
        raise TypeError(f"not an expression: {e!r}")

    def wrap(self, e: ast.Expr, minimum: int) -> str:
        text = self.text(e)
        return text if _level(e) >= minimum else f"({text})"

    def receiver(self, e: ast.Expr) -> str:
        text = self.text(e)
        return f"({text})" if _level(e) < _POSTFIX or isinstance(e, ast.Number) else text


def format_hook(hook: ast.Hook) -> str:
    """``@skip_if(bb.done)``, ``@on_success(bb.n = bb.n + 1)``: a pre-condition or post-action in .task text."""
    if hook.condition is not None:
        return f"@{hook.kind}({format_expr(hook.condition)})"
    if hook.kind in ast.ANNOTATIONS:
        return f"@{hook.kind}" if hook.when == "before" else f"@{hook.kind}({hook.when})"
    return f"@{hook.kind}(" + ", ".join(f"bb.{o.name} = {format_expr(o.value)}" for o in hook.assignments) + ")"


def yaml_hooks(n: ast.TreeNode) -> dict:
    """The YAML entries of a node's pre-conditions and post-actions (``_skip_if: bb.done``)."""
    return {f"_{h.kind}": yaml_expr(h.condition) if h.condition is not None else h.when if h.kind in ast.ANNOTATIONS
            else {o.name: yaml_expr(o.value) for o in h.assignments} for h in n.hooks}


def yaml_expr(e: ast.Expr):
    """An expression as a YAML value: plain numbers and bools natively, lists as lists, else its text."""
    if isinstance(e, ast.Number) and e.unit is None:
        _number(e.value)
        return e.value
    if isinstance(e, ast.Bool):
        return e.value
    if isinstance(e, ast.ListExpr):
        return [yaml_expr(i) for i in e.items]
    return format_expr(e)
