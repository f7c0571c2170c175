"""Peg-in-ring assembly with force feedback (experiment B of the skill-transfer paper).

- :mod:`skilldsl.assembly.geometry`: where the ring stands, the heights the task and the experiment use;
- :mod:`skilldsl.assembly.scene`: the cell as a scene (the ring, the peg on the flange, the start above an
  estimate; ``tasks/scenes/peg_ring.yaml``);
- :mod:`skilldsl.assembly.scoring`: the ``peg_in_ring`` scorer (ground truth: the true ring centre);
- :mod:`skilldsl.assembly.motions`: scripted Cartesian motions and insertions (calibration, baseline);
- :mod:`skilldsl.assembly.dataset`: the initial BLS data set (insertions 2 mm from the true centre);
- :mod:`skilldsl.assembly.trial`: one run of the tree in the cell of a start point;
- :mod:`skilldsl.assembly.experiment`: many trials with one BLS learning across them, and the blind baseline;
- :mod:`skilldsl.assembly.report`: :func:`evaluate_peg_ring`, the report and plots;
- :mod:`skilldsl.assembly.campaign`: the ``peg_ring`` campaign (``skilldsl eval tasks/peg_ring.task``) and
  ``peg_ring_wrench_only`` (``--campaign peg_ring_wrench_only``: the BLS with the paper's input, the wrench alone).

The tree itself is ``tasks/peg_ring.task``; its BLS nodes are :mod:`skilldsl.nodes.bls`. This package is a plugin
(:mod:`skilldsl.plugins`): it registers the scorer its scene names and its campaigns; PyBullet is loaded only
when a cell is built.
"""

__all__ = ["RING_XY", "PegRingGeometry", "evaluate_peg_ring", "register", "run_peg_ring_trials"]


def register(registry) -> None:
    """The peg-in-ring plugin: its scorer (which its scene names) and its campaigns."""
    from skilldsl.hyperparameters import Param

    registry.scorer("peg_in_ring", "skilldsl.assembly.scoring:PegInRing",
                    options=(Param("ring", ("str",), default="ring"),
                             Param("inserted_depth", ("float",), default=0.010, low=0.0),
                             Param("prediction", ("str",), default="predict ring")),
                    doc="the peg in the ring's hole at the end, and where it was after each prediction")
    registry.campaign("skilldsl.assembly.campaign:CAMPAIGN")
    registry.campaign("skilldsl.assembly.campaign:WRENCH_ONLY_CAMPAIGN")


def __getattr__(name: str):
    if name in ("RING_XY", "PegRingGeometry"):
        from skilldsl.assembly import geometry

        return getattr(geometry, name)
    if name == "run_peg_ring_trials":
        from skilldsl.assembly.experiment import run_peg_ring_trials

        return run_peg_ring_trials
    if name == "evaluate_peg_ring":
        from skilldsl.assembly.report import evaluate_peg_ring

        return evaluate_peg_ring
    raise AttributeError(f"module 'skilldsl.assembly' has no attribute {name!r}")
