"""One run of the peg-in-ring tree: a trial of the experiment, in the cell of its start point.

:func:`run_tree_trial` runs the task (already bound and compiled) in the scene of a start point
(:func:`~skilldsl.assembly.scene.peg_ring_scene`: the peg above ``estimate``, the ring at
:data:`~skilldsl.assembly.geometry.RING_XY`) through the one run path (:mod:`skilldsl.launch`), with a BLS policy
store shared across trials, and returns the scorer's verdict (ground truth, scoring only): the peg in the ring,
and every insertion point relative to the true centre. A recorder (:class:`~skilldsl.replay.RunRecorder`) films
a second cell built from the same scene; it does not change the run.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class TreeTrial:
    """The tree's result and the ground-truth score of one trial: insertion points [m] relative to the true
    ring centre, in order (the last is where the peg ended), whether it is in the ring, robot time [s]."""

    result: object
    points: list[list[float]] = field(default_factory=list)
    inserted: bool = False
    sim_time: float = 0.0

    @property
    def status(self) -> str:
        return self.result.status


def run_tree_trial(compiled, estimate, seed: int, store, max_time: float = 400.0, trace=None, recorder=None,
                   listener=None, arm=None) -> TreeTrial:
    """Run ``compiled`` (the peg-in-ring task) once with the peg starting above ``estimate`` (x, y) [m];
    ``listener(outcome)`` as for :func:`skilldsl.runtime.loop.run`; ``arm`` the cell's arm (default the xArm6)."""
    from skilldsl.assembly.scene import peg_ring_scene
    from skilldsl.launch.run import Episode, prepare

    estimate = np.asarray(estimate, dtype=float)[:2]
    with prepare(Episode(compiled, scene=peg_ring_scene(estimate), arm=arm, seed=seed)) as run:
        result = run.tick(trace=recorder.trace_path if recorder is not None else trace, max_time=max_time,
                          listener=listener, recorder=None if recorder is None else recorder.attach,
                          services={"bls": store}, metadata={"estimate": estimate.tolist()})
        details = result.score.details
        return TreeTrial(result, details["points"], details["inserted"], run.robot.time)
