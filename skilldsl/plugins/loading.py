"""Finding and loading plugins: installed entry points, modules a task imports, plugins added from Python.

A plugin is loaded at most once per process, when first needed: when a task imports it, or when skilldsl
looks for an encoder, a node kind or a campaign it does not know (then every installed plugin is loaded).
A plugin that fails is remembered as broken with a message naming it; the others are unaffected.
"""

from __future__ import annotations

import importlib
import logging
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

from skilldsl.plugins.registry import NODE_KINDS, Plugin, PluginError, Reference, Registry, add_node_kind, describe

GROUP = "skilldsl.plugins"
log = logging.getLogger("skilldsl.plugins")

_PLUGINS: dict[str, Plugin] = {}        # every plugin loaded so far (broken ones too), by name
_ADDED: dict[str, tuple[Callable, str]] = {}
_installed: dict[str, Any] | None = None
_own_checked = False


def installed() -> dict[str, Any]:
    """The entry points of group ``skilldsl.plugins`` by name (read once; the first of a name wins)."""
    global _installed
    if _installed is None:
        from importlib.metadata import entry_points

        _installed = {}
        for entry in sorted(entry_points(group=GROUP), key=lambda e: e.name):
            _installed.setdefault(entry.name, entry)
    return _installed


def add_plugin(name: str, register: Callable, origin: str = "added from Python") -> None:
    """A plugin without an installation: from now on ``import NAME`` and :func:`load_all` load it like an
    installed one (a program's own plugin, or a test's)."""
    _ADDED[name] = (register, origin)


def remove_plugin(name: str) -> None:
    """Forget plugin ``name`` (added or loaded): its encoders, node kinds, scorers and campaigns are found no more.
    Its actions and conditions are :func:`skilldsl.lang.registry.unregister_plugin`'s to remove."""
    _ADDED.pop(name, None)
    plugin = _PLUGINS.pop(name, None)
    for kind in plugin.node_kinds if plugin is not None else ():
        NODE_KINDS.pop(kind.keyword, None)


def load_plugin(name: str) -> Plugin | None:
    """The installed (or added) plugin ``name``, loaded once; None if there is none by that name.

    Raises :class:`PluginError` when the plugin is broken.
    """
    plugin = _PLUGINS.get(name)
    if plugin is None:
        if name in _ADDED:
            register, origin = _ADDED[name]
            plugin = _load(name, origin, lambda: register)
        elif name in installed():
            entry = installed()[name]
            plugin = _load(name, _origin(entry), entry.load)
        else:
            return None
    if plugin.error:
        raise PluginError(plugin.error)
    return plugin


def import_plugin(name: str, folder: str | Path | None = None) -> Plugin | None:
    """What ``import NAME`` in a task file does: load plugin NAME if one is installed (or added), else import
    the Python module NAME from ``sys.path`` or, failing that, from ``folder`` (the task file's). A module with
    a ``register`` function is a plugin by that name; other modules are only imported (None).

    Raises :class:`PluginError` for a broken plugin, ModuleNotFoundError when there is nothing by that name, and
    whatever the module raises.
    """
    plugin = load_plugin(name)
    if plugin is not None:
        return plugin
    module = _import_module(name, folder)
    register = getattr(module, "register", None)
    if not callable(register):
        return None
    plugin = _load(name, f"module {name} ({getattr(module, '__file__', None) or 'no file'})", lambda: register)
    if plugin.error:
        raise PluginError(plugin.error)
    return plugin


def _import_module(name: str, folder: str | Path | None):
    try:
        return importlib.import_module(name)
    except ModuleNotFoundError as error:
        missing = error.name is not None and (name == error.name or name.startswith(error.name + "."))
        if folder is None or not missing:
            raise
    folder = str(Path(folder).resolve())
    added = folder not in sys.path
    if added:
        sys.path.append(folder)
    try:
        importlib.invalidate_caches()   # the folder's files may be newer than the import system's listing
        return importlib.import_module(name)
    finally:
        if added:
            sys.path.remove(folder)


def load_all() -> list[Plugin]:
    """Every installed and added plugin, each loaded once; a broken one is skipped with a warning naming it."""
    global _own_checked
    if not _own_checked:
        _own_checked = True
        _check_own_entry_points()
    for name in [*installed(), *_ADDED]:
        if name not in _PLUGINS:
            try:
                load_plugin(name)
            except PluginError as error:
                log.warning(f"{error.message}; skipped")
    return loaded()


def loaded() -> list[Plugin]:
    """The plugins loaded so far that work, by name."""
    return [plugin for _, plugin in sorted(_PLUGINS.items()) if plugin.error is None]


def _load(name: str, origin: str, get_register: Callable[[], Callable]) -> Plugin:
    plugin = Plugin(name, origin)
    _PLUGINS[name] = plugin
    try:
        register = get_register()
        if not callable(register):
            raise TypeError(f"{register!r} is not callable (a plugin names a function register(registry))")
        register(Registry(plugin, _owner))
    except Exception as error:  # noqa: BLE001 - a plugin's code: a message naming it, never a traceback
        plugin.fail(describe(error))
        return plugin
    for kind in plugin.node_kinds:
        add_node_kind(kind)
    return plugin


def _origin(entry) -> str:
    distribution = getattr(entry, "dist", None)
    return f"entry point {entry.name} = {entry.value}" + (f" of {distribution.name}" if distribution else "")


def _owner(what: str, name: str) -> str | None:
    """The loaded plugin that has encoder (node kind, campaign) ``name`` already, or None."""
    for plugin in loaded():
        if what == "encoder" and name in plugin.encoders:
            return plugin.name
        if what == "node kind" and any(kind.keyword == name for kind in plugin.node_kinds):
            return plugin.name
        if what == "campaign" and any(getattr(c, "name", None) == name for c in plugin.campaigns):
            return plugin.name
        if what == "scorer" and name in plugin.scorers:
            return plugin.name
    return None


def _check_own_entry_points() -> None:
    """skilldsl's experiments and campaigns are plugins too: say so when its installation lacks them."""
    from importlib.metadata import PackageNotFoundError, distribution

    try:
        declared = distribution("skilldsl").entry_points.select(group=GROUP)
    except PackageNotFoundError:
        declared = ()
    if not declared:
        log.warning("skilldsl's own plugins (its experiments and campaigns) are not installed: install skilldsl "
                    "from its folder (pip install -e .) to declare their entry points")


def encoders() -> dict[str, type]:
    """The encoders of every plugin, by name (loads the installed plugins)."""
    return {name: cls for plugin in load_all() for name, cls in plugin.encoders.items()}


def node_kinds() -> dict[str, Any]:
    """The node kinds of every plugin, by keyword (loads the installed plugins)."""
    load_all()
    return dict(NODE_KINDS)


def campaigns() -> list[Any]:
    """The campaigns of every plugin (loads the installed plugins, and the campaigns they name); a campaign
    that cannot be loaded, or whose name an earlier plugin's campaign has, is dropped with a warning."""
    found: dict[str, Any] = {}
    for plugin in load_all():
        kept = []
        for campaign in plugin.campaigns:
            try:
                campaign = campaign.resolve() if isinstance(campaign, Reference) else campaign
            except PluginError as error:
                log.warning(f"{error.message}; skipped")
                continue
            if found.setdefault(campaign.name, campaign) is not campaign:
                log.warning(f"plugin '{plugin.name}': campaign '{campaign.name}' is registered by another plugin "
                            "already; skipped")
                continue
            kept.append(campaign)
        plugin.campaigns = kept
    return list(found.values())


def scorers() -> dict[str, Any]:
    """The scorers of every plugin (:class:`~skilldsl.plugins.registry.ScorerDeclaration`), by name (loads the
    installed plugins)."""
    return {name: declaration for plugin in load_all() for name, declaration in plugin.scorers.items()}


def scorer(name: str) -> Any:
    """The scorer called ``name`` (a :class:`~skilldsl.plugins.registry.ScorerDeclaration`), or None: from the
    plugins loaded so far (a task's import loads its own), else from every installed one."""
    for plugin in loaded():
        if name in plugin.scorers:
            return plugin.scorers[name]
    return scorers().get(name)
