"""Compiling blackboard names (the :class:`~skilldsl.compiler.tree.Compiler` mixes this in): the scope of
each instance of a scoped subtree, the key each ``bb.`` name writes, and the declared type of each key.

Instances are numbered per subtree in the order they are compiled, so that the keys are the same in every
run of a task: the first ``grasp`` keeps its own entries under ``/grasp@1/``.
"""

from __future__ import annotations

from collections import Counter
from typing import Any

from skilldsl.lang import ast
from skilldsl.nodes.entries import BlackboardScope, OutputPort


class EntryCompiler:
    """Blackboard scopes of a compilation; the compiler provides ``task``, ``reporter``, ``value`` and
    ``static``."""

    def start_entries(self) -> None:
        self.entries = BlackboardScope()
        #: blackboard key -> declared type (the task's entries, the subtree instances' ports)
        self.entry_types = {"/" + e.name: e.type for e in self.task.blackboard if e.type}
        self._instances: Counter[str] = Counter()

    def entry_key(self, name: str, span) -> str:
        """The key a write of ``bb.name`` goes to in the current scope: an entry of the task's blackboard by
        its name (as the trace always showed it), any other by its absolute key (``/grasp@1/at``)."""
        target = self.entries.resolve(name)
        if not isinstance(target, str):
            self.reporter.error(f"bb.{name} is an input port: it cannot be written", span)
            target = self.entries.prefix + name
        return target[1:] if target.count("/") == 1 else target

    def types_of(self, keys) -> dict[str, str]:
        """Key (as :meth:`entry_key` gives it) -> declared type, for the keys of a declared type."""
        absolute = {key: key if key.startswith("/") else "/" + key for key in keys}
        return {key: self.entry_types[a] for key, a in absolute.items() if a in self.entry_types}

    def output_port(self, option: ast.Option, declared: str) -> OutputPort:
        """The :class:`OutputPort` an action's factory gets for ``port = bb.entry``."""
        name = option.value.name if isinstance(option.value, ast.Blackboard) else option.name
        if not isinstance(option.value, ast.Blackboard):
            self.reporter.error(f"output port '{option.name}' is connected to a blackboard entry", option.span)
        key = self.entry_key(name, option.span)
        return OutputPort(option.name, key, self.types_of([key]).get(key, declared or None))

    def initial_entries(self) -> dict[str, Any]:
        """The values the declared entries start with (their defaults, known before the run)."""
        return {"/" + e.name: self.static(e.default, f"the default of bb.{e.name}")
                for e in self.task.blackboard if e.default is not None}

    def instance_entries(self, subtree: ast.Subtree, args: dict[str, ast.Expr]) -> BlackboardScope:
        """The scope of a new instance of scoped ``subtree`` whose call (in the current scope) gives ``args``:
        a port connected to ``bb.entry`` is that entry of the caller, an input port given an expression (or
        left to its default) reads it, an unconnected output port is the instance's own entry."""
        self._instances[subtree.name] += 1
        prefix = f"/{subtree.name}@{self._instances[subtree.name]}/"
        remap: dict[str, Any] = {}
        for port in subtree.ports:
            given = args.get(port.name, port.default if port.port == "in" else None)
            if isinstance(given, ast.Blackboard):
                remap[port.name] = self.entries.resolve(given.name)
            elif given is not None:
                remap[port.name] = self.value(given)
            key = remap.get(port.name, prefix + port.name)
            if isinstance(key, str) and port.type:
                self.entry_types.setdefault(key, port.type)
        return BlackboardScope(prefix, self.entries, remap, autoremap=subtree.scope == "autoremap")
