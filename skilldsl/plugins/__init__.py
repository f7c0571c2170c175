"""Plugins: packages that add actions, conditions, node kinds, encoders, scorers and campaigns to skilldsl.

A plugin is a function ``register(registry)`` (:class:`~skilldsl.plugins.registry.Registry`), declared by an
installed package as an entry point of group ``skilldsl.plugins``::

    [project.entry-points."skilldsl.plugins"]
    my_plugin = "my_plugin:register"

A task file's ``import my_plugin`` activates it for that task (its actions and conditions); its encoders, node
kinds, scorers (which scenes name) and campaigns serve everything once it is loaded. skilldsl's own experiments
(``skilldsl.wiping``, ``skilldsl.assembly``) and campaigns (``skilldsl.evaluation``) are plugins declared in its
own pyproject.toml. docs/plugins.md shows a complete one.

- :mod:`~skilldsl.plugins.registry`: what ``register`` receives, the record of one plugin, lazy references;
- :mod:`~skilldsl.plugins.loading`: entry points, task imports, plugins added from Python, lookups.
"""

from skilldsl.plugins.loading import (
    GROUP,
    add_plugin,
    campaigns,
    encoders,
    import_plugin,
    installed,
    load_all,
    load_plugin,
    loaded,
    node_kinds,
    remove_plugin,
    scorer,
    scorers,
)
from skilldsl.plugins.registry import Plugin, PluginError, Reference, Registry, ScorerDeclaration

__all__ = ["GROUP", "Plugin", "PluginError", "Reference", "Registry", "ScorerDeclaration", "add_plugin",
           "campaigns", "encoders", "import_plugin", "installed", "load_all", "load_plugin", "loaded", "node_kinds",
           "remove_plugin", "scorer", "scorers"]
