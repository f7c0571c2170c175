"""The Lark parser of ``grammar/skilltask.lark`` and the transformer of its expression rules.

The grammar file is packaged with skilldsl (``skilldsl/grammar/skilltask.lark``) and loaded once. The same
parser reads whole ``.task`` files (start symbol ``start``) and single expressions embedded in YAML task
files (start symbol ``expr``), so both syntaxes share one expression language.
"""

from __future__ import annotations

import functools
import math

from lark import Lark, Token, Transformer, v_args
from lark.exceptions import UnexpectedCharacters, UnexpectedEOF, UnexpectedInput, UnexpectedToken

from skilldsl.files.limits import MAX_INTEGER_DIGITS
from skilldsl.lang import ast, kinds
from skilldsl.lang.errors import Diagnostic, did_you_mean

#: Deepest bracket nesting accepted before parsing (the transformer recurses per level).
MAX_NESTING = 64


class LiteralError(ValueError):
    """A number literal out of range (raised inside the transformer; the fronts report it at ``span``)."""

    def __init__(self, message: str, span: ast.Span | None):
        super().__init__(message)
        self.message, self.span = message, span


def number_literal(text: str, span: ast.Span | None = None) -> int | float:
    """The value of number literal ``text``: an int without ``.``/exponent, else a float; LiteralError when
    the integer is longer than MAX_INTEGER_DIGITS or the float is not finite."""
    if not any(c in text for c in ".eE"):
        if len(text.lstrip("+-")) > MAX_INTEGER_DIGITS:
            raise LiteralError(f"integer of {len(text.lstrip('+-'))} digits (at most {MAX_INTEGER_DIGITS})", span)
        return int(text)
    value = float(text)
    if not math.isfinite(value):
        raise LiteralError(f"number {text[:20]}{'...' if len(text) > 20 else ''} is too large (not finite)", span)
    return value


def literal_error(error: Exception) -> LiteralError | None:
    """The LiteralError behind a transformer's VisitError, if that is what it is."""
    original = getattr(error, "orig_exc", None)
    return original if isinstance(original, LiteralError) else None


@functools.cache
def parser() -> Lark:
    """The LALR parser of the task grammar, from its shipped tables (:mod:`skilldsl.lang.parser_tables`)."""
    from skilldsl.lang.parser_tables import load_parser

    return load_parser()


def unescape(literal: str) -> str:
    """The value of a quoted string literal (``"..."`` or ``'...'``) with ``\\`` escapes resolved."""
    body, out, i = literal[1:-1], [], 0
    escapes = {"n": "\n", "t": "\t", "\\": "\\", '"': '"', "'": "'"}
    while i < len(body):
        ch = body[i]
        if ch == "\\" and i + 1 < len(body):
            out.append(escapes.get(body[i + 1], body[i + 1]))
            i += 2
        else:
            out.append(ch)
            i += 1
    return "".join(out)


def quote(value: str) -> str:
    """A double-quoted literal for ``value`` that :func:`unescape` reads back unchanged."""
    escaped = value.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n").replace("\t", "\\t")
    return f'"{escaped}"'


class Positions:
    """Maps positions in a parsed text to spans in the file: ``line``/``column`` of the text's start."""

    def __init__(self, path: str, line: int = 1, column: int = 1):
        self.path, self.line, self.column = path, line, column

    def _at(self, line: int, column: int) -> tuple[int, int]:
        return line + self.line - 1, column + (self.column - 1 if line == 1 else 0)

    def span(self, meta) -> ast.Span | None:
        if getattr(meta, "empty", True):
            return None
        line, column = self._at(meta.line, meta.column)
        end_line, end_column = self._at(meta.end_line, meta.end_column)
        return ast.Span(self.path, line, column, end_line, end_column)

    def token_span(self, token: Token) -> ast.Span:
        line, column = self._at(token.line or 1, token.column or 1)
        end_line, end_column = self._at(token.end_line or 1, token.end_column or 1)
        return ast.Span(self.path, line, column, end_line, end_column)


@v_args(meta=True)
class ExpressionTransformer(Transformer):
    """Builds :mod:`skilldsl.lang.ast` expressions from the expression rules of the grammar."""

    def __init__(self, positions: Positions):
        super().__init__()
        self.positions = positions

    def _s(self, meta):
        return self.positions.span(meta)

    def number(self, meta, children):
        text, unit = children
        value = number_literal(str(text), self._s(meta))
        return ast.Number(value, str(unit) if unit is not None else None, span=self._s(meta))

    def string(self, meta, children):
        return ast.String(unescape(str(children[0])), span=self._s(meta))

    def true(self, meta, children):
        return ast.Bool(True, span=self._s(meta))

    def false(self, meta, children):
        return ast.Bool(False, span=self._s(meta))

    def name(self, meta, children):
        return ast.Name(str(children[0]), span=self._s(meta))

    def blackboard(self, meta, children):
        return ast.Blackboard(str(children[0]), span=self._s(meta))

    def call(self, meta, children):
        return ast.Call(str(children[0]), _present(children[1:]), span=self._s(meta))

    def method(self, meta, children):
        return ast.Method(children[0], str(children[1]), _present(children[2:]), span=self._s(meta))

    def attribute(self, meta, children):
        return ast.Attribute(children[0], str(children[1]), span=self._s(meta))

    def vector(self, meta, children):
        return ast.Vector(tuple(children), span=self._s(meta))

    def list(self, meta, children):
        return ast.ListExpr(_present(children), span=self._s(meta))

    def neg(self, meta, children):
        (operand,) = children
        # Normal form: "-3" is the literal -3, not a negation (see docs/language.md, "Numbers").
        if isinstance(operand, ast.Number) and _nonnegative(operand.value) and _bare(operand, self._s(meta)):
            return ast.Number(-operand.value, operand.unit, span=self._s(meta))
        return ast.Unary("-", operand, span=self._s(meta))

    def not_(self, meta, children):
        return ast.Unary("not", children[0], span=self._s(meta))

    def binary(self, meta, children):
        left, op, right = children
        return ast.Binary(str(op), left, right, span=self._s(meta))

    compare = binary

    def and_(self, meta, children):
        return ast.Binary("and", children[0], children[1], span=self._s(meta))

    def conditional(self, meta, children):
        then, condition, otherwise = children
        return ast.Conditional(condition, then, otherwise, span=self._s(meta))

    def or_(self, meta, children):
        return ast.Binary("or", children[0], children[1], span=self._s(meta))


def _present(items) -> tuple:
    return tuple(item for item in items if item is not None)


def _nonnegative(value) -> bool:
    return value >= 0 and not (isinstance(value, float) and str(value).startswith("-"))


def _bare(operand: ast.Number, span: ast.Span | None) -> bool:
    """True when the number literal directly follows the minus sign (not parenthesised)."""
    if operand.span is None or span is None:
        return True
    return (operand.span.end_line, operand.span.end_column) == (span.end_line, span.end_column)


_READABLE = {
    "NAME": "a name",
    "NUMBER": "a number",
    "INT": "an integer",
    "STRING": "a string",
    "UNIT": "a unit",
    "COMPARE": "a comparison",
    "ADD": "'+' or '-'",
    "MUL": "'*' or '/'",
    "$END": "end of input",
}


def syntax_diagnostic(error: UnexpectedInput, positions: Positions, text: str | None = None) -> Diagnostic:
    """A readable diagnostic for a Lark parse error, with what was expected and a did-you-mean hint.
    With the source ``text``, an unexpected end of input is placed at the end of the text."""
    line, column = getattr(error, "line", 1) or 1, getattr(error, "column", 1) or 1
    at_end = isinstance(error, UnexpectedEOF) or getattr(getattr(error, "token", None), "type", "") == "$END"
    if at_end and text is not None:
        body = text.rstrip()
        line = body.count("\n") + 1
        column = len(body) - (body.rfind("\n") + 1) + 1
    line, column = positions._at(line, column)
    span = ast.Span(positions.path, max(1, line), max(1, column))
    expected = sorted(_expected_names(error))
    hint = None
    if isinstance(error, UnexpectedToken) and error.token.type != "$END":
        found = f"'{error.token}'"
        if error.token.type == "NAME":
            hint = did_you_mean(str(error.token), [e.strip("'") for e in expected])
    elif isinstance(error, UnexpectedCharacters):
        found = f"character {error.char!r}"
    elif isinstance(error, UnexpectedEOF) or getattr(getattr(error, "token", None), "type", "") == "$END":
        found = "end of input"
    else:
        found = "input"
    nodes = [e for e in expected if e.strip("'") in kinds.node_kinds()]
    if len(nodes) >= 5:
        expected = sorted(set(expected) - set(nodes)) + ["a node (sequence, fallback, skill, condition, ...)"]
    message = f"syntax error: unexpected {found}"
    if expected:
        shown = ", ".join(expected[:24]) + (", ..." if len(expected) > 24 else "")
        message += f"; expected {shown}"
    return Diagnostic(message, span, hint=hint)


def _expected_names(error: UnexpectedInput) -> set[str]:
    names = getattr(error, "expected", None) or getattr(error, "allowed", None) or set()
    interactive = getattr(error, "interactive_parser", None)
    if interactive is not None:
        try:
            names = interactive.accepts() or names  # exact for this state (LALR lookaheads are merged)
        except Exception:  # noqa: BLE001 - fall back to the table's lookaheads
            pass
    lark = parser()
    out = set()
    for name in names:
        if name == "KIND":  # the decorator-shaped kinds (skilldsl.lang.kinds), read as names
            out.update(f"'{k.keyword}'" for k in kinds.node_kinds().values() if k.generic)
            continue
        if name in _READABLE:
            out.add(_READABLE[name])
            continue
        try:
            pattern = lark.get_terminal(name).pattern
        except KeyError:
            out.add(name)
            continue
        if pattern.type == "str":
            out.add(f"'{pattern.value}'")
        else:
            out.add(name.lower())
    return out
