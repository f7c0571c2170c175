"""The base of AST nodes: immutable dataclasses whose methods are shared, not generated per class.

``@dataclass(frozen=True)`` compiles an ``__init__``, ``__eq__``, ``__hash__``, ``__repr__``, ``__setattr__``
and ``__delattr__`` for every class (six ``exec`` calls each on Python 3.11): for the fifty AST classes that
was most of ``skilldsl check``'s start-up. Here every subclass of :class:`Node` is still a frozen dataclass
(its annotated fields, ``dataclasses.field`` options, :func:`dataclasses.fields` and
:func:`dataclasses.replace` work as before, and a plugin may declare its own node with
``@dataclass(frozen=True)``), but its methods are not generated: :class:`Node` provides ``__init__``, ``__eq__``,
``__hash__``, ``__repr__`` and the refusal of assignments once, driven by each class's field table::

    class Number(Expr):
        value: int | float
        unit: str | None = None

Semantics are those of ``@dataclass(frozen=True)``: positional arguments in field order (keyword-only fields
excepted), equality and hashing over the fields with ``compare=True`` between instances of the same class,
``repr`` over those with ``repr=True``, and assignment raising :class:`dataclasses.FrozenInstanceError`.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import MISSING, FrozenInstanceError, dataclass, field, fields
from typing import ClassVar, dataclass_transform


@dataclass(frozen=True)
class Span:
    """A source range: ``path``, 1-based ``line`` and ``column`` of the first character, optional end."""

    path: str
    line: int
    column: int
    end_line: int | None = None
    end_column: int | None = None

    def __str__(self) -> str:
        return f"{self.path}:{self.line}:{self.column}"


class _Layout:
    """A node class's field table, computed once when the class is declared."""

    __slots__ = ("names", "positional", "defaults", "compared", "shown", "children")

    def __init__(self, cls: type):
        table = fields(cls)
        self.names = frozenset(f.name for f in table)
        self.positional = tuple(f.name for f in table if not f.kw_only)
        self.defaults = {f.name: f.default for f in table if f.default is not MISSING}
        self.compared = tuple(f.name for f in table if f.compare)
        self.shown = tuple(f.name for f in table if f.repr)
        self.children = tuple(f.name for f in table if f.name != "span")


@dataclass_transform(frozen_default=True, field_specifiers=(field,))
class Node:
    """Base of every AST node (expressions, tree nodes, declarations)."""

    _layout: ClassVar[_Layout]
    span: Span | None = field(default=None, compare=False, repr=False, kw_only=True)

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        _declare(cls)

    def __init__(self, *args, **kwargs):
        layout = self._layout
        if len(args) > len(layout.positional):
            raise TypeError(f"{type(self).__name__}() takes {len(layout.positional)} positional arguments but "
                            f"{len(args)} were given")
        values = dict(zip(layout.positional, args, strict=False))  # fewer arguments than fields: defaults
        for name in kwargs:
            if name in values:
                raise TypeError(f"{type(self).__name__}() got multiple values for argument {name!r}")
            if name not in layout.names:
                raise TypeError(f"{type(self).__name__}() got an unexpected keyword argument {name!r}")
        values.update(kwargs)
        missing = [name for name in layout.positional if name not in values and name not in layout.defaults]
        if missing:
            raise TypeError(f"{type(self).__name__}() missing required arguments: {', '.join(map(repr, missing))}")
        self.__dict__.update({**layout.defaults, **values})

    def _key(self) -> tuple:
        return tuple([getattr(self, name) for name in self._layout.compared])

    def __eq__(self, other):
        if other.__class__ is not self.__class__:
            return NotImplemented
        return self._key() == other._key()

    def __hash__(self) -> int:
        return hash(self._key())

    def __repr__(self) -> str:
        shown = ", ".join(f"{name}={getattr(self, name)!r}" for name in self._layout.shown)
        return f"{type(self).__qualname__}({shown})"

    def children_nodes(self) -> Iterator[Node]:
        """Every direct AST child (in field order), flattening tuples."""
        for name in self._layout.children:
            value = getattr(self, name)
            if isinstance(value, Node):
                yield value
            elif isinstance(value, tuple):
                yield from (v for v in value if isinstance(v, Node))

    def walk(self) -> Iterator[Node]:
        """This node and all its descendants, depth first, iteratively (safe for deep trees)."""
        stack: list[Node] = [self]
        while stack:
            node = stack.pop()
            yield node
            stack.extend(reversed(list(node.children_nodes())))


def _declare(cls: type) -> None:
    """Make ``cls`` a frozen dataclass whose methods are Node's, and record its field table.

    The ``__setattr__`` and ``__delattr__`` that ``frozen=True`` adds are removed again: Node's refuse every
    assignment, and a plugin's own ``@dataclass(frozen=True)`` on the class may then add its pair.
    """
    dataclass(init=False, repr=False, eq=False, frozen=True)(cls)
    if cls is not Node:
        del cls.__setattr__, cls.__delattr__
    cls._layout = _Layout(cls)


def _refuse_assignment(self, name, value=None):
    raise FrozenInstanceError(f"cannot assign to field {name!r}")


_declare(Node)
Node.__setattr__ = _refuse_assignment
Node.__delattr__ = _refuse_assignment
