"""Registered conditions and actions, so that task files can use them and validation knows them.

    from skilldsl.lang.registry import register_condition, register_action

    # a predicate usable in expressions: condition cup_full(drink)
    register_condition("cup_full", ("marker",), function=lambda env, marker: ...)
    # an action node: action push(distance = 0.1)
    register_action("push", {"distance": "number"}, factory=make_push_behaviour)

Validation checks names, arities and argument types against these signatures. ``function`` and
``factory`` are what the compiler calls; the language itself never runs them.

Names registered from Python like this belong to the program and every task can use them. A plugin's names
(:mod:`skilldsl.plugins`) are visible only to the tasks that ``import`` the plugin: ``actions(plugins_of(task))``
and ``conditions(plugins_of(task))`` are the names one task can use.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

from skilldsl.lang.ast import TYPES
from skilldsl.plugins import PluginError, load_plugin


@dataclass(frozen=True)
class ConditionSpec:
    """A user predicate: positional argument types, and the function computing it (robot-side)."""

    name: str
    params: tuple[str, ...] = ()
    function: Callable | None = field(default=None, compare=False)
    doc: str = ""


@dataclass(frozen=True)
class ActionSpec:
    """A user action: keyword argument types, the required ones, a behaviour factory, whether it takes
    time on the robot (RUNNING over several ticks), and its ports (name -> type). A call gives each input
    port an expression, read at run time (``action push(towards = bb.target)``: the factory gets a
    :class:`skilldsl.nodes.InputPort`, whose ``read(env)`` evaluates it; a parameter's value is known
    before the run), and connects each output port to an entry of its blackboard (``action detect(found =
    bb.where)``: the factory gets a :class:`skilldsl.nodes.OutputPort`, whose ``write`` checks the type)."""

    name: str
    params: Mapping[str, str] = field(default_factory=dict)
    required: frozenset[str] = frozenset()
    factory: Callable | None = field(default=None, compare=False)
    long_running: bool = True
    doc: str = ""
    outputs: Mapping[str, str] = field(default_factory=dict)
    inputs: Mapping[str, str] = field(default_factory=dict)


#: owner -> name -> spec; the owner is a plugin's name, or None for the program's own names
_CONDITIONS: dict[str | None, dict[str, ConditionSpec]] = {None: {}}
_ACTIONS: dict[str | None, dict[str, ActionSpec]] = {None: {}}
_ADOPTED: set[str] = set()


def _check_types(types, name: str) -> None:
    for t in types:
        if any(part not in TYPES for part in t.split("|")):
            raise ValueError(f"{name}: unknown type {t!r} (types: {', '.join(TYPES)})")


def _check_name(name: str) -> None:
    if not name.isidentifier():
        raise ValueError(f"{name!r} is not a valid name")


def register_condition(name: str, params=(), function: Callable | None = None, doc: str = "",
                       plugin: str | None = None) -> ConditionSpec:
    """Register predicate ``name`` taking positional arguments of types ``params`` (e.g. ``("marker",)``).

    It then reads ``name(arg, ...)`` in conditions and expressions and has type ``bool`` (in the tasks that
    import ``plugin``, if given). Registering a name again replaces it. Raises ValueError for an unknown type
    or a name of a built-in function.
    """
    from skilldsl.lang.expressions import FUNCTIONS

    _check_name(name)
    if name in FUNCTIONS:
        raise ValueError(f"{name!r} is a built-in function")
    params = tuple(params)
    _check_types(params, name)
    spec = ConditionSpec(name, params, function, doc)
    _CONDITIONS.setdefault(plugin, {})[name] = spec
    return spec


def register_action(name: str, params: Mapping[str, str] | None = None, factory: Callable | None = None,
                    required=None, long_running: bool = True, doc: str = "", plugin: str | None = None,
                    outputs: Mapping[str, str] | None = None, inputs: Mapping[str, str] | None = None) -> ActionSpec:
    """Register action ``name`` with keyword arguments ``params`` (name -> type); all are required unless
    ``required`` lists a subset. Used as ``action name(arg = value)`` in the tree (of the tasks that import
    ``plugin``, if given). ``inputs`` and ``outputs`` (name -> type) are its input ports (required unless
    ``required`` leaves them out) and output ports (optional at a call: ``action name(port = bb.entry)``)."""
    _check_name(name)
    params, inputs, outputs = dict(params or {}), dict(inputs or {}), dict(outputs or {})
    _check_types([*params.values(), *inputs.values(), *outputs.values()], name)
    names = [*params, *inputs, *outputs]
    if len(set(names)) != len(names):
        raise ValueError(f"{name}: a name is given twice among parameters, input and output ports")
    required = frozenset([*params, *inputs] if required is None else required)
    if not required <= {*params, *inputs}:
        raise ValueError(f"{name}: required arguments {sorted(required - {*params, *inputs})} are not parameters")
    spec = ActionSpec(name, params, required, factory, long_running, doc, outputs, inputs)
    _ACTIONS.setdefault(plugin, {})[name] = spec
    return spec


def unregister(name: str, plugin: str | None = None) -> None:
    """Remove a registered condition or action of the program (or of ``plugin``); no error if absent."""
    _CONDITIONS.get(plugin, {}).pop(name, None)
    _ACTIONS.get(plugin, {}).pop(name, None)


def adopt(plugin: str) -> None:
    """Check the actions and conditions plugin ``plugin`` declares (loading it if need be) and make them usable
    by the tasks that import it. Raises :class:`~skilldsl.plugins.PluginError` for a broken plugin, or one that
    declares an invalid signature (it is then broken); nothing happens when there is no plugin of that name."""
    if plugin in _ADOPTED:
        return
    found = load_plugin(plugin)
    if found is None:
        return
    try:
        for name, arguments in found.actions.items():
            register_action(name, **arguments, plugin=plugin)
        for name, arguments in found.conditions.items():
            register_condition(name, **arguments, plugin=plugin)
    except ValueError as error:
        unregister_plugin(plugin)
        raise found.fail(f"ValueError: {error}") from None
    _ADOPTED.add(plugin)


def unregister_plugin(plugin: str) -> None:
    """Remove every condition and action of ``plugin``."""
    _CONDITIONS.pop(plugin, None)
    _ACTIONS.pop(plugin, None)
    _ADOPTED.discard(plugin)


def names_of_plugin(plugin: str) -> set[tuple[str, str]]:
    """The ("action" | "condition", name) pairs that ``plugin`` registers."""
    return ({("action", name) for name in _ACTIONS.get(plugin, {})}
            | {("condition", name) for name in _CONDITIONS.get(plugin, {})})


def plugins_of(task) -> tuple[str, ...]:
    """The plugins whose names ``task`` (an :class:`~skilldsl.lang.ast.Task`, or None) can use: its imports."""
    return tuple(item.module for item in getattr(task, "imports", ()))


def conditions(plugins=()) -> dict[str, ConditionSpec]:
    """The program's conditions and those of ``plugins``, by name (a copy). Two plugins a task imports may not
    share a name (the loader reports it)."""
    return _visible(_CONDITIONS, plugins)


def actions(plugins=()) -> dict[str, ActionSpec]:
    """The program's actions and those of ``plugins``, by name (a copy). Two plugins a task imports may not
    share a name (the loader reports it)."""
    return _visible(_ACTIONS, plugins)


def _visible(owners: dict, plugins) -> dict:
    visible = dict(owners[None])
    for plugin in plugins:
        try:
            adopt(plugin)
        except PluginError:  # reported where the task imports it; its names stay unknown
            continue
        visible.update(owners.get(plugin, {}))
    return visible
