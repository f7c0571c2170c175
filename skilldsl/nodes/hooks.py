"""Pre-conditions and post-actions of a node, BehaviorTree.CPP v4's ``_skipIf`` ... ``_post`` on py_trees.

:class:`Hooked` decorates the node that carries them. When the node starts (it is not RUNNING) its
pre-conditions are checked in the order ``failure_if``, ``success_if``, ``skip_if``, ``while``: the first
that decides answers FAILURE, SUCCESS or *skipped* without ticking the node; ``while`` is checked again at
every tick while the node runs, and when it turns false the node is halted and skipped. When the node ends
with SUCCESS or FAILURE (its own result or one a pre-condition decided) ``on_success`` or ``on_failure``
runs, then ``post``; ``on_halted`` runs when the node is halted while RUNNING.

py_trees has no SKIPPED status. A skipped node answers its parent the status that lets the parent go on as
BehaviorTree.CPP's does with SKIPPED: FAILURE inside a fallback (the next child is tried), SUCCESS anywhere
else (:attr:`Hooked.skip_status`, set by the compiler). The trace records it as SKIPPED
(:attr:`Hooked.trace_status`).
"""

from __future__ import annotations

import enum
from typing import Any

import numpy as np
import py_trees

from skilldsl.errors import UserError
from skilldsl.nodes.conditions import located
from skilldsl.nodes.context import BlackboardKeyMissing, MarkerNotVisible, NotInView, RunContext, Value
from skilldsl.nodes.primitives import SetBlackboard

Status = py_trees.common.Status
#: Pre-conditions in the order they are checked.
PRE_ORDER = ("failure_if", "success_if", "skip_if", "while")
_DECIDES = {"failure_if": Status.FAILURE, "success_if": Status.SUCCESS}


class TraceStatus(enum.Enum):
    """A status the trace records beside py_trees' own."""

    SKIPPED = "SKIPPED"


class _Skip:
    """The decision of a pre-condition to skip the node."""


class Hooked(py_trees.decorators.Decorator):
    """``child`` with pre-conditions ``pre`` (kind -> boolean Value) and post-actions ``post`` (kind ->
    ``[(blackboard key, Value), ...]`` assigned in order). A condition or assignment that cannot be evaluated
    makes the node FAILURE, with the located reason as its feedback message."""

    def __init__(self, name: str, child: py_trees.behaviour.Behaviour, pre: dict[str, Value],
                 post: dict[str, list[tuple[str, Value]]], source: str | None = None,
                 types: dict[str, str] | None = None):
        super().__init__(name=name, child=child)
        self.pre = [(kind, pre[kind]) for kind in PRE_ORDER if kind in pre]
        self.post = {kind: SetBlackboard(f"{name} {kind}", assignments[0][0], assignments[0][1], source,
                                         more=assignments[1:], types=types) for kind, assignments in post.items()}
        self.source = source
        self.skip_status = Status.SUCCESS
        self.skipped = False
        self.context: RunContext | None = None

    @property
    def trace_status(self) -> Status | TraceStatus:
        """The status as the trace records it: SKIPPED when a pre-condition skipped the node."""
        return TraceStatus.SKIPPED if self.skipped and self.status is not Status.INVALID else self.status

    def setup(self, **kwargs: Any) -> None:
        context = kwargs.get("context")
        if not isinstance(context, RunContext):
            raise RuntimeError(f"'{self.name}' needs setup(context=RunContext(...)) for its conditions")
        self.context = context
        for action in self.post.values():
            action.setup(**kwargs)

    def tick(self):
        outcome = self._pre_conditions(running=self.status is Status.RUNNING)
        if outcome is None:
            self.feedback_message = ""
            yield from self.decorated.tick()
            outcome = self.decorated.status
        self.skipped = outcome is _Skip
        if self.skipped:
            self.status = self.skip_status
            yield self
            return
        if outcome is not Status.RUNNING:
            outcome = self._post_actions(outcome)
            self.stop(outcome)
        self.status = outcome
        yield self

    def update(self) -> Status:  # tick() decides; py_trees requires the method
        return self.status

    def stop(self, new_status: Status) -> None:
        halted = new_status is Status.INVALID and self.status is Status.RUNNING
        super().stop(new_status)
        if new_status is Status.INVALID:
            self.skipped = False
        if halted:
            self._run("on_halted")

    # ------------------------------------------------------------------------------------------ helpers
    def _pre_conditions(self, running: bool):
        """None (tick the node), a status, or ``_Skip``; ``while`` alone is checked while RUNNING."""
        env = None
        for kind, condition in self.pre:
            if running and kind != "while":
                continue
            env = env or self.context.environment()
            holds = self._holds(kind, condition, env)
            if holds is None:
                return Status.FAILURE
            if kind == "while" and not holds:
                self.feedback_message = "while is false"
                if running:
                    self.decorated.stop(Status.INVALID)
                    self._run("on_halted")
                return _Skip
            if kind != "while" and holds:
                self.feedback_message = f"{kind} is true"
                return _DECIDES.get(kind, _Skip)
        return None

    def _holds(self, kind: str, condition: Value, env) -> bool | None:
        try:
            result = condition(env)
        except (MarkerNotVisible, BlackboardKeyMissing, NotInView) as missing:
            self.feedback_message = f"{kind}: {missing}"
            return None
        except UserError as error:
            self.feedback_message = f"{kind}: {located(error, self.source)}"
            return None
        if not isinstance(result, bool | np.bool_):
            self.feedback_message = f"{kind} must be true or false, got {type(result).__name__} {result!r}"
            return None
        return bool(result)

    def _post_actions(self, outcome: Status) -> Status:
        first = "on_success" if outcome is Status.SUCCESS else "on_failure"
        for kind in (first, "post"):
            if not self._run(kind):
                return Status.FAILURE
        return outcome

    def _run(self, kind: str) -> bool:
        """Run post-action ``kind`` if the node has it; False (and the reason noted) when it failed."""
        action = self.post.get(kind)
        if action is None or action.update() is Status.SUCCESS:
            return True
        self.feedback_message = f"{kind}: {action.feedback_message}"
        return False
