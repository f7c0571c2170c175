"""Scripted leaves for semantics tests: each answers a fixed sequence of statuses, one per tick."""

from __future__ import annotations

import py_trees

from skilldsl.nodes.base import Leaf

S, F, R = py_trees.common.Status.SUCCESS, py_trees.common.Status.FAILURE, py_trees.common.Status.RUNNING
INVALID = py_trees.common.Status.INVALID


class Scripted(Leaf):
    """Answers ``script[k]`` on the k-th tick of each run (the last entry repeats); counts its runs/halts.

    A ``kind="condition"`` leaf finishes every tick, so its script runs across runs: entry k on tick k.
    """

    def __init__(self, name: str, *script: py_trees.common.Status, kind: str = "action"):
        super().__init__(name)
        self.script = script
        self.kind = kind
        self.runs = 0
        self.ticks = 0
        self.halts = 0
        self.step = 0

    def initialise(self) -> None:
        self.runs += 1
        if self.kind != "condition":
            self.step = 0

    def update(self) -> py_trees.common.Status:
        self.ticks += 1
        status = self.script[min(self.step, len(self.script) - 1)]
        self.step += 1
        return status

    def terminate(self, new_status: py_trees.common.Status) -> None:
        if new_status == INVALID and self.status == R:
            self.halts += 1


class Outcomes(Leaf):
    """Run k (counting from 0) answers ``outcomes[k]`` at once (the last entry repeats)."""

    def __init__(self, name: str, *outcomes: py_trees.common.Status):
        super().__init__(name)
        self.outcomes = outcomes
        self.runs = 0

    def update(self) -> py_trees.common.Status:
        status = self.outcomes[min(self.runs, len(self.outcomes) - 1)]
        self.runs += 1
        return status
