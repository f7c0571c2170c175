"""Blackboard scopes and typed entries at run time: where a ``bb.`` name of a subtree instance lives.

py_trees has one blackboard whose keys may be namespaced (``/grasp@1/at``). A :class:`BlackboardScope`
maps the names written in one subtree instance to those keys, as BehaviorTree.CPP's per-subtree
blackboards with remapping do: a port connected at the call (``at = bb.where``) is the caller's entry, an
input port given an expression reads as that expression (evaluated in the caller's scope), any other name
is the instance's own (``/grasp@1/name``), or with ``autoremap`` the caller's entry of the same name.
The task's scope maps ``name`` to ``/name``, as the blackboard always did.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from skilldsl.errors import UserError
from skilldsl.geometry import Pose


class BlackboardScope:
    """The blackboard names of one scope: ``prefix`` their namespace, ``remap`` port name -> the caller's
    key (a string) or the :data:`~skilldsl.nodes.Value` of an input port's expression, ``autoremap``
    whether other names are the ``parent``'s."""

    def __init__(self, prefix: str = "/", parent: BlackboardScope | None = None,
                 remap: Mapping[str, str | Callable] | None = None, autoremap: bool = False):
        self.prefix, self.parent, self.autoremap = prefix, parent, autoremap
        self.remap = dict(remap or {})

    def resolve(self, name: str) -> str | Callable:
        """The blackboard key of ``name`` here, or the Value an input port reads."""
        target = self.remap.get(name)
        if target is not None:
            return target
        if self.autoremap and self.parent is not None:
            return self.parent.resolve(name)
        return self.prefix + name


def type_name(value: Any) -> str:
    """The language type of a run-time value (see :mod:`skilldsl.lang.evaluate`)."""
    if isinstance(value, bool | np.bool_):
        return "bool"
    if isinstance(value, int | float | np.integer | np.floating):
        return "number"
    if isinstance(value, np.ndarray):
        return "vector" if value.shape == (3,) else "list"
    if isinstance(value, Pose):
        return "pose"
    if isinstance(value, str):
        return "string"
    return type(value).__name__


def conforms(value: Any, expected: str | None) -> bool:
    """Whether ``value`` may be written to an entry of type ``expected`` (None: any). A marker is its name."""
    if not expected:
        return True
    found = type_name(value)
    return found == expected or (expected == "marker" and found in ("string", "number"))


class EntryTypeError(UserError):
    """A value of the wrong type written to a typed blackboard entry."""


def check_entry(key: str, value: Any, expected: str | None) -> None:
    """Raise :class:`EntryTypeError` when ``value`` does not conform to the declared type of entry ``key``."""
    if not conforms(value, expected):
        shown = key.rsplit("/", 1)[-1]
        raise EntryTypeError(f"bb.{shown} is a {expected}, but the value written is a {type_name(value)}")


class InputPort:
    """An input port of a user action (BehaviorTree.CPP's ``getInput``): ``read(env)`` evaluates the
    expression the call gave it, now (``env``: the run's :class:`~skilldsl.nodes.Environment`; a
    :class:`~skilldsl.nodes.UserAction` passes its own when none is given)."""

    def __init__(self, name: str, value: Callable):
        self.name, self.value = name, value
        self.context = None

    def read(self, env=None) -> Any:
        return self.value(env if env is not None else self.context.environment())

    def __repr__(self) -> str:
        return f"InputPort({self.name!r})"


class OutputPort:
    """An output port of a user action, connected to blackboard ``key`` (BehaviorTree.CPP's
    ``setOutput``): ``write(value)`` checks ``value`` against the entry's ``type`` and writes it, through
    ``context`` (the run's :class:`~skilldsl.nodes.RunContext`; a :class:`~skilldsl.nodes.UserAction` sets
    it at setup, a behaviour of one's own passes its own). A mistyped value raises :class:`EntryTypeError`."""

    def __init__(self, name: str, key: str, type: str | None = None):
        self.name, self.key, self.type = name, key, type
        self.context = None

    def write(self, value: Any, context=None, writer: str = "skilldsl") -> None:
        check_entry(self.key, value, self.type)
        (context or self.context).write(self.key, value, writer=writer)

    def __repr__(self) -> str:
        return f"OutputPort({self.name!r} -> {self.key!r})"
