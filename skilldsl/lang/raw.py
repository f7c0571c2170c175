"""The neutral syntax tree both front ends produce and :mod:`skilldsl.lang.build` turns into the AST.

It has the shape of a YAML document (mappings with ordered, possibly duplicated keys; lists; scalars),
each part with its span. The grammar front end also places already-parsed :class:`~skilldsl.lang.ast.Expr`
values in it; the YAML front end leaves expressions as strings, parsed by the builder.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from skilldsl.lang.ast import Expr, Span


@dataclass
class RawScalar:
    """A scalar: str, int, float, bool or None, as ``yaml.safe_load`` would give it."""

    value: object
    span: Span | None = None


@dataclass
class RawList:
    items: list = field(default_factory=list)
    span: Span | None = None


@dataclass
class Entry:
    """One ``key: value`` of a mapping; ``key_span`` is where the key is written."""

    key: str
    value: RawScalar | RawList | RawMap | Expr
    key_span: Span | None = None


@dataclass
class RawMap:
    entries: list[Entry] = field(default_factory=list)
    span: Span | None = None

    def add(self, key: str, value, key_span: Span | None = None) -> RawMap:
        self.entries.append(Entry(key, value, key_span))
        return self

    def keys(self) -> list[str]:
        return [e.key for e in self.entries]


Raw = RawScalar | RawList | RawMap | Expr


def span_of(value) -> Span | None:
    return getattr(value, "span", None)
