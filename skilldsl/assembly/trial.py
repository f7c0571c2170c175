"""One run of the peg-in-ring tree in a fresh cell: a trial of the experiment, or ``skilldsl run
tasks/peg_ring.task``.

:func:`run_tree_trial` builds the robot of a :class:`~skilldsl.assembly.cell.PegRingCell` with the peg above the
task's ``estimate`` (the ring at :data:`~skilldsl.assembly.cell.RING_XY`), runs the compiled tree with a BLS policy
store, and scores the end from ground truth with the cell's scorer (scoring only): the peg in the ring, and every
insertion point relative to the true centre. A recorder (:class:`~skilldsl.replay.RunRecorder`) films a second cell
built the same way; it does not change the run. """

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from skilldsl.assembly.cell import PegRingCell
from skilldsl.errors import UserError

#: the blackboard entries of a bounded search (tasks/peg_ring.task): the next insertion point, and the index of
#: the fallback's spiral point it is (0: the BLS chose it); absolute names, as the compiled task keys them
TARGET, SPIRAL = "/target", "/spiral"


@dataclass
class TreeTrial:
    """The tree's result and the ground-truth score of one trial: insertion points [m] relative to the true
    ring centre, in order (the last is where the peg ended), whether it is in the ring, robot time [s].

    When the task keeps its search on the blackboard (:data:`TARGET`, :data:`SPIRAL`), ``estimates`` are the
    points it chose for each insertion, xy [m] relative to the prior estimate (the search's own view: no
    ground truth), and ``fallback`` says which of them the fallback's spiral chose; both empty otherwise."""

    result: object
    points: list[list[float]] = field(default_factory=list)
    inserted: bool = False
    sim_time: float = 0.0
    estimates: list[list[float]] = field(default_factory=list)
    fallback: list[bool] = field(default_factory=list)

    @property
    def status(self) -> str:
        return self.result.status

    @property
    def success(self) -> bool:
        return self.inserted and self.status == "SUCCESS"

    @property
    def reason(self) -> str:
        if self.result.reason or self.success:
            return self.result.reason
        return "the tree succeeded but the peg is not in the ring"

    @property
    def duration(self) -> float:
        return self.result.duration

    def summary(self) -> dict:
        return {"status": self.status, "success": self.success, "reason": self.reason, "duration": self.duration,
                "inserted": self.inserted, "attempts": len(self.points) - 1, "points": self.points}


def run_tree_trial(compiled, estimate, seed: int, store, max_time: float = 400.0, trace=None, recorder=None,
                   listener=None, arm=None) -> TreeTrial:
    """Run ``compiled`` (the peg-in-ring task) once with the peg starting above ``estimate`` (x, y) [m];
    ``listener(outcome)`` as for :func:`skilldsl.runtime.loop.run`; ``arm`` the cell's arm (default the xArm6)."""
    from skilldsl.runtime.loop import run

    estimate = np.asarray(estimate, dtype=float)[:2]
    cell = PegRingCell(estimate, seed=seed, arm=arm)
    robot = cell.build()
    score = cell.scorer(robot)
    points: list[list[float]] = []
    estimates: list[list[float]] = []
    fallback: list[bool] = []

    def insertion_ended() -> None:
        """The insertion that just ended: where the peg is (scoring) and where the search meant it to be."""
        points.append(score.peg_offset().tolist())
        if TARGET in context.entries:
            estimates.append((np.asarray(context.read(TARGET), dtype=float)[:2] - estimate).tolist())
            fallback.append(bool(context.read(SPIRAL)) if SPIRAL in context.entries else False)

    def hear(outcome) -> None:
        if outcome.node.endswith("predict ring") and outcome.status == "SUCCESS":
            insertion_ended()
        if listener is not None:
            listener(outcome)

    try:
        context = compiled.context(robot)
        context.services["bls"] = store
        monitor = None
        if recorder is not None:
            monitor = recorder.attach(robot, cell.build)
            trace = recorder.trace_path
        result = run(compiled.tree, context, max_time=max_time, listener=hear, trace=trace, monitor=monitor,
                     metadata={"task": compiled.task.name, "seed": seed, "estimate": estimate.tolist()})
        insertion_ended()
        return TreeTrial(result, points, score.peg_inserted(), robot.time, estimates, fallback)
    finally:
        robot.close()


def run_in_peg_ring_cell(task_path: str | Path, params=None, seed: int = 0, trace=None, max_time: float = 400.0,
                         disturbances=(), recorder=None, listener=None, arm=None) -> TreeTrial:
    """``skilldsl run`` of a peg-in-ring task: one trial from the task's ``estimate``, with a fresh BLS (the
    cell of the :mod:`skilldsl.assembly` plugin, see :func:`skilldsl.api.cell_runner`)."""
    from skilldsl.api import compile as compile_task
    from skilldsl.api import load_task
    from skilldsl.nodes.bls import PolicyStore
    from skilldsl.sim.description import DEFAULT_ARM

    if disturbances:
        raise UserError("--disturb: the peg-in-ring cell injects no disturbances")
    compiled = compile_task(load_task(task_path), params or {}, arm=arm or DEFAULT_ARM)
    estimate = np.asarray(compiled.params.get("estimate", (0.40, 0.0, 0.0)), dtype=float)
    return run_tree_trial(compiled, estimate, seed, PolicyStore(), max_time=max_time, trace=trace, recorder=recorder,
                          listener=listener, arm=arm)
