"""Peg-in-ring assembly with force feedback (experiment B of the skill-transfer paper).

- :mod:`skilldsl.assembly.objects`: the peg (38 mm, chamfered) and the ring (40 mm hole), from the sim's primitives;
- :mod:`skilldsl.assembly.cell`: :class:`PegRingCell` (robot and scorer of one episode), :class:`PegRingRobot`, heights;
- :mod:`skilldsl.assembly.motions`: scripted Cartesian motions and insertions (calibration, baseline);
- :mod:`skilldsl.assembly.dataset`: the initial BLS data set (insertions 2 mm from the true centre);
- :mod:`skilldsl.assembly.experiment`: many trials with one BLS learning across them, and the blind baseline;
- :mod:`skilldsl.assembly.trial`: one run of the tree in a fresh cell (``skilldsl run tasks/peg_ring.task``);
- :mod:`skilldsl.assembly.report`: :func:`evaluate_peg_ring`, the report and plots;
- :mod:`skilldsl.assembly.campaign`: the ``peg_ring`` campaign (``skilldsl eval tasks/peg_ring.task``) and
  ``peg_ring_wrench_only`` (``--campaign peg_ring_wrench_only``: the BLS with the paper's input, the wrench alone).

The tree itself is ``tasks/peg_ring.task``; its BLS nodes are :mod:`skilldsl.nodes.bls`. This package is a plugin
(:mod:`skilldsl.plugins`): a task that imports it runs in the peg-in-ring cell; PyBullet is loaded only then.
"""

__all__ = ["RING_XY", "PegRingCell", "PegRingGeometry", "PegRingRobot", "evaluate_peg_ring", "register",
           "run_peg_ring_trials"]


_CELL_NAMES = ("RING_XY", "PegRingCell", "PegRingGeometry", "PegRingRobot")


def register(registry) -> None:
    """The peg-in-ring plugin: its cell (for the tasks that import it) and its campaign."""
    registry.cell("skilldsl.assembly.trial:run_in_peg_ring_cell")
    registry.campaign("skilldsl.assembly.campaign:CAMPAIGN")
    registry.campaign("skilldsl.assembly.campaign:WRENCH_ONLY_CAMPAIGN")


def __getattr__(name: str):
    if name in _CELL_NAMES:
        from skilldsl.assembly import cell

        return getattr(cell, name)
    if name == "run_peg_ring_trials":
        from skilldsl.assembly.experiment import run_peg_ring_trials

        return run_peg_ring_trials
    if name == "evaluate_peg_ring":
        from skilldsl.assembly.report import evaluate_peg_ring

        return evaluate_peg_ring
    raise AttributeError(f"module 'skilldsl.assembly' has no attribute {name!r}")
