"""The pour cell: the :class:`~skilldsl.sim.cell.Cell` of a POUR_DRINK episode.

A scene (objects, tags, particles) and a seed make the robot, a :class:`~skilldsl.evaluation.judge.Judge`
scores the episode from ground truth, and the task campaign's scripted
:class:`~skilldsl.evaluation.disturbances.Disturbance` events act on its world.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from skilldsl.evaluation.disturbances import Disturbance
from skilldsl.evaluation.judge import Judge


@dataclass(frozen=True)
class PourCell:
    """``scene``: a :class:`~skilldsl.scenes.spec.SceneSpec`; ``arm``: the robot file or shipped arm (default
    the xArm6)."""

    scene: Any
    seed: int = 0
    arm: Any = None

    def build(self):
        from skilldsl.sim import PyBulletRobot

        return PyBulletRobot(self.scene, seed=self.seed, arm=self.arm)

    def scorer(self, robot, params: dict[str, Any], marker_ids: dict[str, int]) -> Judge:
        return Judge(robot, params, marker_ids)

    def disturb(self, robot, disturbances) -> None:
        """``disturbances``: :class:`~skilldsl.evaluation.disturbances.Disturbance` objects or their dicts."""
        for disturbance in disturbances:
            if isinstance(disturbance, dict):
                disturbance = Disturbance.from_dict(disturbance)
            disturbance.install(robot)
