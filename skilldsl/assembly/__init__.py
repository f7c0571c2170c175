"""Peg-in-ring assembly with force feedback (experiment B of the skill-transfer paper).

- :mod:`skilldsl.assembly.objects`: the peg (38 mm, chamfered) and the ring (40 mm hole) in PyBullet;
- :mod:`skilldsl.assembly.cell`: :class:`PegRingRobot`, the xArm6 cell of one episode, and its heights;
- :mod:`skilldsl.assembly.motions`: scripted Cartesian motions and insertions (calibration, baseline);
- :mod:`skilldsl.assembly.dataset`: the initial BLS data set (insertions 2 mm from the true centre);
- :mod:`skilldsl.assembly.experiment`: many trials with one BLS learning across them, and the blind baseline;
- :mod:`skilldsl.assembly.report`: :func:`evaluate_peg_ring` (``skilldsl eval tasks/peg_ring.task``), plots.

The tree itself is ``tasks/peg_ring.task``; its BLS nodes are :mod:`skilldsl.nodes.bls`.
"""

import skilldsl.nodes.bls  # noqa: F401  (installs the predict / learn compile hooks)
from skilldsl.assembly.cell import RING_XY, PegRingGeometry, PegRingRobot

__all__ = ["RING_XY", "PegRingGeometry", "PegRingRobot", "evaluate_peg_ring", "run_peg_ring_trials"]


def __getattr__(name: str):
    if name == "run_peg_ring_trials":
        from skilldsl.assembly.experiment import run_peg_ring_trials

        return run_peg_ring_trials
    if name == "evaluate_peg_ring":
        from skilldsl.assembly.report import evaluate_peg_ring

        return evaluate_peg_ring
    raise AttributeError(f"module 'skilldsl.assembly' has no attribute {name!r}")
