"""The ``stacked`` scorer: one object set down on another (a scene names it: ``scorer: {kind: stacked, object:
cup, onto: block}``), judged from ground truth when the tree has ended (:func:`skilldsl.sim.scoring.resting_on`:
released, upright, its bottom on the other's top face)."""

from __future__ import annotations

from skilldsl.launch.scoring import Score


class Stacked:
    """Scores whether ``object`` stands on ``onto``'s top face, released and upright (``robot``, ``run``: what
    every scorer is given, :mod:`skilldsl.launch.scoring`)."""

    def __init__(self, robot, run, object: str, onto: str) -> None:       # noqa: A002 - the scene's option name
        for name in (object, onto):
            if run.scene.object_named(name) is None:
                from skilldsl.errors import UserError

                raise UserError(f"scorer stacked: the scene {run.scene.name} has no object {name!r}")
        self.robot, self.object, self.onto = robot, object, onto

    def score(self, result) -> Score:
        from skilldsl.sim import scoring

        success, summary = scoring.resting_on(self.robot, self.object, self.onto)
        top, support = scoring.object_pose(self.robot, self.object), scoring.object_pose(self.robot, self.onto)
        offset = (support.inverse() * top).position
        return Score(success, summary, {"offset_m": [round(float(v), 4) for v in offset],
                                        "tilt_deg": round(scoring.tilt_deg(top), 2)})
