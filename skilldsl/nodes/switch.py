"""BehaviorTree.CPP's Switch on py_trees: one child per case value, chosen afresh at every tick."""

from __future__ import annotations

import typing
from typing import Any

import numpy as np
import py_trees

from skilldsl.errors import UserError
from skilldsl.nodes.conditions import located
from skilldsl.nodes.context import BlackboardKeyMissing, MarkerNotVisible, NotInView, RunContext, Value

Status = py_trees.common.Status


class Switch(py_trees.composites.Composite):
    """Ticks ``children[i]`` for the first ``cases[i]`` equal to the value of ``variable``, else the child
    after the cases (the default) when there is one, else answers FAILURE; the status is the ticked child's.
    Both values are evaluated at every tick: when the value turns to another case the running child is halted.
    A value that cannot be evaluated makes the switch FAILURE, with the located reason."""

    def __init__(self, name: str, variable: Value, cases: list[Value],
                 children: typing.Sequence[py_trees.behaviour.Behaviour], source: str | None = None):
        if not len(cases) <= len(children) <= len(cases) + 1:
            raise ValueError(f"a switch of {len(cases)} cases has {len(cases)} or {len(cases) + 1} children")
        super().__init__(name=name, children=list(children))
        self.variable, self.cases, self.source = variable, list(cases), source
        self.context: RunContext | None = None

    def setup(self, **kwargs: Any) -> None:
        context = kwargs.get("context")
        if not isinstance(context, RunContext):
            raise RuntimeError(f"switch '{self.name}' needs setup(context=RunContext(...))")
        self.context = context

    def tick(self) -> typing.Iterator[py_trees.behaviour.Behaviour]:
        if self.status is not Status.RUNNING:
            self.current_child = None
            self.initialise()
        chosen = self._choose()
        if self.current_child is not None and self.current_child is not chosen \
                and self.current_child.status is Status.RUNNING:
            self.current_child.stop(Status.INVALID)
        self.current_child = chosen
        if chosen is None:
            new_status = Status.FAILURE
        else:
            yield from chosen.tick()
            new_status = chosen.status
        if new_status is not Status.RUNNING:
            self.stop(new_status)
        self.status = new_status
        yield self

    def _choose(self) -> py_trees.behaviour.Behaviour | None:
        env = self.context.environment()
        try:
            value = self.variable(env)
            index = next((i for i, case in enumerate(self.cases) if _equal(value, case(env))), len(self.cases))
        except (MarkerNotVisible, BlackboardKeyMissing, NotInView) as missing:
            self.feedback_message = str(missing)
            return None
        except UserError as error:
            self.feedback_message = located(error, self.source)
            return None
        if index == len(self.children):
            self.feedback_message = f"no case matches {value!r} and there is no default"
            return None
        self.feedback_message = f"case {index + 1}" if index < len(self.cases) else "default"
        return self.children[index]


def _equal(a, b) -> bool:
    """Equality of expression values: vectors element-wise, a bool never equal to a number."""
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return np.shape(a) == np.shape(b) and bool(np.all(np.asarray(a) == np.asarray(b)))
    if isinstance(a, bool | np.bool_) != isinstance(b, bool | np.bool_):
        return False
    return bool(a == b)
