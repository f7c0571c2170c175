"""The peg-in-ring scorer (``scorer: peg_in_ring`` in a scene), from GROUND TRUTH: the true ring centre, which
the tree never sees (it knows only its prior estimate).

:class:`PegInRing` records where the peg is relative to the true centre after every prediction of the ring
policy (each is an attempt, as the paper's Figure 11 counts them: the insertion at the start point is not one)
and where it ended, and judges the end: the peg is in the ring when its tip is at least ``inserted_depth``
below the ring top, inside the hole. A run succeeds when the tree succeeded and the peg is in the ring.
"""

from __future__ import annotations

import numpy as np

from skilldsl.launch.scoring import Score


class PegInRing:
    """Scores a peg-in-ring run (see the module docstring): ``ring`` names the scene's ring, ``prediction``
    the node (the last name of its path) whose successes are attempts."""

    def __init__(self, robot, run, ring: str = "ring", inserted_depth: float = 0.010,
                 prediction: str = "predict ring") -> None:
        ring_spec, tool = run.scene.object_named(ring), run.scene.tool
        if ring_spec is None or ring_spec.kind != "ring" or tool is None or tool.kind != "peg":
            raise ValueError(f"scorer peg_in_ring: the scene needs a ring called {ring!r} and a peg tool")
        self.robot, self.prediction = robot, prediction
        self.ring_xy = np.asarray(ring_spec.xy, dtype=float)
        self.clearance = ring_spec.radius - tool.radius
        self.inserted_z = ring_spec.height - inserted_depth + tool.tip
        self.points: list[list[float]] = []

    def peg_offset(self) -> np.ndarray:
        """True (x, y) offset [m] of the peg axis from the ring centre."""
        return self.robot.tcp_pose().position[:2] - self.ring_xy

    def peg_inserted(self) -> bool:
        """The tip is at least ``inserted_depth`` below the ring top, inside the hole."""
        inside = np.linalg.norm(self.peg_offset()) < self.clearance + 1e-4
        return bool(inside and self.robot.tcp_pose().position[2] < self.inserted_z + 1e-4)

    def hear(self, outcome, node) -> None:
        if outcome.node.endswith(self.prediction) and outcome.status == "SUCCESS":
            self.points.append(self.peg_offset().tolist())

    def score(self, result) -> Score:
        self.points.append(self.peg_offset().tolist())
        inserted = self.peg_inserted()
        attempts = len(self.points) - 1
        summary = (f"the peg is in the ring after {attempts} attempt(s)" if inserted
                   else f"the peg is not in the ring ({attempts} attempt(s))")
        return Score(inserted and result.status == "SUCCESS", summary,
                     {"inserted": inserted, "attempts": attempts, "points": list(self.points)})
