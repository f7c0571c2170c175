"""The base class of skilldsl's leaves: a py_trees Behaviour that receives the run context at setup."""

from __future__ import annotations

from typing import Any

import py_trees

from skilldsl.nodes.context import RunContext


class Leaf(py_trees.behaviour.Behaviour):
    """A behaviour that talks to the robot through the :class:`RunContext` given to ``setup(context=...)``.

    ``source`` is where the node was written (``path:line:col``), prefixed to run-time messages.
    """

    #: "condition" or "action"; the runtime reports actions' outcomes
    kind = "action"

    def __init__(self, name: str, source: str | None = None):
        super().__init__(name=name)
        self.source = source
        self.context: RunContext | None = None

    def setup(self, **kwargs: Any) -> None:
        context = kwargs.get("context")
        if not isinstance(context, RunContext):
            raise RuntimeError(f"{type(self).__name__} '{self.name}' needs setup(context=RunContext(...))")
        self.context = context

    @property
    def robot(self):
        return self.context.robot

    def fail(self, message: str) -> py_trees.common.Status:
        """Set ``feedback_message`` and return FAILURE."""
        self.feedback_message = message
        return py_trees.common.Status.FAILURE
