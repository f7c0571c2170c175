"""What a plugin's ``register(registry)`` receives, and the record of what one plugin added.

    def register(registry):
        registry.action("beep", {"times": "number"}, factory="my_plugin.actions:make_beep", long_running=False)
        registry.condition("within_reach", ("marker",), function="my_plugin.conditions:within_reach")
        registry.encoder(StraightLine)
        registry.scorer("parts_sorted", "my_plugin.scoring:PartsSorted", options=(Param("bin", ("str",)),))
        registry.campaign("my_plugin.campaign:CAMPAIGN")

Functions, factories, scorers and campaigns may be given as ``"module:attribute"`` references, imported on
first use: a ``register`` that imports nothing heavy keeps skilldsl's start-up as fast as without the plugin.
"""

from __future__ import annotations

import importlib
import sysconfig
import traceback
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from operator import attrgetter
from pathlib import Path
from typing import Any

from skilldsl.errors import UserError


class PluginError(UserError):
    """A plugin that cannot be loaded or used: its message names the plugin and what went wrong."""


def describe(error: BaseException) -> str:
    """``Type: message (at file.py:line)``: what went wrong in a plugin's code, without the traceback (the line
    is the last one in the plugin's code, if any)."""
    skipped = ("<", sysconfig.get_path("stdlib"), str(Path(__file__).parent))   # frozen, stdlib, plugin loading
    frames = [f for f in traceback.extract_tb(error.__traceback__) if not f.filename.startswith(skipped)]
    where = f" (at {frames[-1].filename.rsplit('/', 1)[-1]}:{frames[-1].lineno})" if frames else ""
    return f"{type(error).__name__}: {error}{where}"


class Reference:
    """A callable or an object named ``"module:attribute"``, imported the first time it is used."""

    def __init__(self, text: str, plugin: str):
        module, colon, attribute = text.partition(":")
        if not (colon and module and attribute):
            raise ValueError(f"{text!r} is not a 'module:attribute' reference")
        self.text, self.plugin = text, plugin
        self._target: Any = None

    def resolve(self) -> Any:
        if self._target is None:
            module, _, attribute = self.text.partition(":")
            try:
                self._target = attrgetter(attribute)(importlib.import_module(module))
            except Exception as error:  # noqa: BLE001 - a plugin's code: a message naming it, never a traceback
                raise PluginError(f"plugin '{self.plugin}': {self.text} cannot be loaded: {describe(error)}") from None
        return self._target

    def __call__(self, *args, **kwargs):
        return self.resolve()(*args, **kwargs)

    def __repr__(self) -> str:
        return f"Reference({self.text!r})"


#: the node kinds loaded plugins brought (:class:`skilldsl.lang.kinds.NodeKind` declarations), by keyword
NODE_KINDS: dict[str, Any] = {}


def add_node_kind(kind: Any) -> None:
    """Offer ``kind`` to the language. The node-kind table (:mod:`skilldsl.lang.kinds`) takes it in when it
    meets a keyword or an AST class it does not know: this package imports nothing of the language, so the
    table reads from it, not the reverse."""
    NODE_KINDS[kind.keyword] = kind


@dataclass(frozen=True)
class ScorerDeclaration:
    """A scorer a plugin registers and scenes name (``scorer: NAME``): ``factory(robot, run, **options)``
    makes one for a run (:mod:`skilldsl.launch.scoring` says what ``run`` holds and what a scorer does);
    ``options`` are the :class:`skilldsl.hyperparameters.Param` declarations of what a scene may set."""

    name: str
    factory: Callable
    options: tuple = ()
    doc: str = ""
    plugin: str = ""


@dataclass
class Plugin:
    """One plugin: its name (what a task imports), where it came from, what it added and, if it is broken, why.

    ``actions`` and ``conditions`` hold the keyword arguments of their declarations, by name: the language
    checks them and makes them usable (:func:`skilldsl.lang.registry.adopt`) when a task imports the plugin.
    """

    name: str
    origin: str
    actions: dict[str, dict[str, Any]] = field(default_factory=dict)
    conditions: dict[str, dict[str, Any]] = field(default_factory=dict)
    encoders: dict[str, type] = field(default_factory=dict)
    node_kinds: list[Any] = field(default_factory=list)
    scorers: dict[str, ScorerDeclaration] = field(default_factory=dict)
    campaigns: list[Any] = field(default_factory=list)
    error: str | None = None

    def fail(self, what: str) -> PluginError:
        """Mark the plugin broken by ``what``; returns the error to raise."""
        self.error = f"plugin '{self.name}' ({self.origin}) failed to load: {what}"
        return PluginError(self.error)


class Registry:
    """What a plugin adds to skilldsl, through its ``register(registry)``.

    Actions and conditions are the plugin's own: a task uses them after ``import PLUGIN``. Encoders, node
    kinds, scorers and campaigns serve every task, skill folder, scene and ``skilldsl eval`` once the plugin
    is loaded (skilldsl loads the installed plugins when it looks for one of these).
    """

    def __init__(self, plugin: Plugin, taken: Callable[[str, str], str | None]):
        self.plugin = plugin
        self._taken = taken   # (what, name) -> the plugin that has it already, or None

    def action(self, name: str, params: Mapping[str, str] | None = None, factory: Callable | str | None = None,
               required=None, long_running: bool = True, doc: str = "",
               inputs: Mapping[str, str] | None = None, outputs: Mapping[str, str] | None = None) -> None:
        """Action ``name`` (as :func:`skilldsl.lang.registry.register_action`): ``action name(arg = value)``;
        ``inputs``/``outputs`` are its blackboard ports (``action name(port = bb.entry)``)."""
        self.plugin.actions[name] = {"params": params, "factory": self._callable(factory), "required": required,
                                     "long_running": long_running, "doc": doc, "inputs": inputs, "outputs": outputs}

    def condition(self, name: str, params=(), function: Callable | str | None = None, doc: str = "") -> None:
        """Predicate ``name`` (as :func:`skilldsl.lang.registry.register_condition`): ``condition name(args)``."""
        self.plugin.conditions[name] = {"params": params, "function": self._callable(function), "doc": doc}

    def encoder(self, cls: type) -> type:
        """A motion encoder class (a subclass of :class:`skilldsl.encoders.Encoder` with a ``name``) that skill
        folders and skill declarations can name; returns ``cls``, so it can decorate the class."""
        name = getattr(cls, "name", "")
        if not isinstance(name, str) or not name:
            raise ValueError(f"encoder {getattr(cls, '__name__', cls)!r} needs a non-empty class attribute 'name'")
        self._claim("encoder", name)
        self.plugin.encoders[name] = cls
        return cls

    def node_kind(self, kind: Any) -> None:
        """A node kind: a :class:`skilldsl.lang.kinds.NodeKind` with its AST class and ``compile`` function
        (decorator-shaped: one argument and at most one child; see docs/plugins.md)."""
        if not isinstance(getattr(kind, "keyword", None), str) or not callable(getattr(kind, "compile", None)):
            raise ValueError("a node kind is a skilldsl.lang.kinds.NodeKind with a compile function")
        self._claim("node kind", kind.keyword)
        self.plugin.node_kinds.append(kind)

    add_node_kind = node_kind

    def scorer(self, name: str, factory: Callable | str, options=(), doc: str = "") -> None:
        """A scorer that scenes can name (``scorer: NAME``): ``factory(robot, run, **options)`` (see
        :class:`ScorerDeclaration`); ``options`` declares what a scene may set
        (:class:`skilldsl.hyperparameters.Param` each; one without a default is required)."""
        if not isinstance(name, str) or not name.isidentifier():
            raise ValueError(f"a scorer's name is an identifier, not {name!r}")
        self._claim("scorer", name)
        self.plugin.scorers[name] = ScorerDeclaration(name, self._callable(factory), tuple(options), doc,
                                                      self.plugin.name)

    def campaign(self, campaign: Any) -> None:
        """An evaluation campaign (a :class:`skilldsl.evaluation.Campaign`, or a reference to one) for
        ``skilldsl eval``."""
        if isinstance(campaign, str):
            campaign = Reference(campaign, self.plugin.name)
        else:
            self._claim("campaign", campaign.name)
        self.plugin.campaigns.append(campaign)

    def _callable(self, target: Callable | str | None) -> Callable | None:
        if isinstance(target, str):
            return Reference(target, self.plugin.name)
        if target is not None and not callable(target):
            raise ValueError(f"{target!r} is neither callable nor a 'module:attribute' reference")
        return target

    def _claim(self, what: str, name: str) -> None:
        owner = self._taken(what, name)
        if owner is not None and owner != self.plugin.name:
            raise ValueError(f"{what} '{name}' is registered by plugin '{owner}' already")
