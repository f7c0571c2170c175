"""User-registered conditions and actions, so that task files can use them and validation knows them.

    from skilldsl.lang.registry import register_condition, register_action

    # a predicate usable in expressions: condition cup_full(drink)
    register_condition("cup_full", ("marker",), function=lambda env, marker: ...)
    # an action node: action push(distance = 0.1)
    register_action("push", {"distance": "number"}, factory=make_push_behaviour)

Validation checks names, arities and argument types against these signatures. ``function`` and
``factory`` are what the compiler calls; the language itself never runs them.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

from skilldsl.lang.ast import TYPES


@dataclass(frozen=True)
class ConditionSpec:
    """A user predicate: positional argument types, and the function computing it (robot-side)."""

    name: str
    params: tuple[str, ...] = ()
    function: Callable | None = field(default=None, compare=False)
    doc: str = ""


@dataclass(frozen=True)
class ActionSpec:
    """A user action: keyword argument types, the required ones, a behaviour factory, and whether it
    takes time on the robot (RUNNING over several ticks)."""

    name: str
    params: Mapping[str, str] = field(default_factory=dict)
    required: frozenset[str] = frozenset()
    factory: Callable | None = field(default=None, compare=False)
    long_running: bool = True
    doc: str = ""


_CONDITIONS: dict[str, ConditionSpec] = {}
_ACTIONS: dict[str, ActionSpec] = {}


def _check_types(types, name: str) -> None:
    for t in types:
        if any(part not in TYPES for part in t.split("|")):
            raise ValueError(f"{name}: unknown type {t!r} (types: {', '.join(TYPES)})")


def _check_name(name: str) -> None:
    if not name.isidentifier():
        raise ValueError(f"{name!r} is not a valid name")


def register_condition(name: str, params=(), function: Callable | None = None, doc: str = "") -> ConditionSpec:
    """Register predicate ``name`` taking positional arguments of types ``params`` (e.g. ``("marker",)``).

    It then reads ``name(arg, ...)`` in conditions and expressions and has type ``bool``. Registering a
    name again replaces it. Raises ValueError for an unknown type or a name of a built-in function.
    """
    from skilldsl.lang.expressions import FUNCTIONS

    _check_name(name)
    if name in FUNCTIONS:
        raise ValueError(f"{name!r} is a built-in function")
    params = tuple(params)
    _check_types(params, name)
    spec = ConditionSpec(name, params, function, doc)
    _CONDITIONS[name] = spec
    return spec


def register_action(name: str, params: Mapping[str, str] | None = None, factory: Callable | None = None,
                    required=None, long_running: bool = True, doc: str = "") -> ActionSpec:
    """Register action ``name`` with keyword arguments ``params`` (name -> type); all are required unless
    ``required`` lists a subset. Used as ``action name(arg = value)`` in the tree."""
    _check_name(name)
    params = dict(params or {})
    _check_types(params.values(), name)
    required = frozenset(params if required is None else required)
    if not required <= set(params):
        raise ValueError(f"{name}: required arguments {sorted(required - set(params))} are not parameters")
    spec = ActionSpec(name, params, required, factory, long_running, doc)
    _ACTIONS[name] = spec
    return spec


def unregister(name: str) -> None:
    """Remove a registered condition or action (no error if absent)."""
    _CONDITIONS.pop(name, None)
    _ACTIONS.pop(name, None)


def conditions() -> dict[str, ConditionSpec]:
    """Registered conditions by name (a copy)."""
    return dict(_CONDITIONS)


def actions() -> dict[str, ActionSpec]:
    """Registered actions by name (a copy)."""
    return dict(_ACTIONS)
