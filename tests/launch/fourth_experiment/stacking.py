"""A fourth experiment's plugin: the scorer of stacking one block on another (the scene names it).

The whole experiment is this scorer, its scene (scenes/stack_blocks.yaml) and its task (stack_blocks.task):
nothing of it is in skilldsl's command line, API or evaluation package.
"""

from __future__ import annotations

import numpy as np

from skilldsl.hyperparameters import Param
from skilldsl.launch.scoring import Score


class BlocksStacked:
    """Scores from ground truth whether block ``top`` rests on block ``bottom``, released and upright."""

    def __init__(self, robot, run, top: str, bottom: str) -> None:
        self.robot, self.top, self.bottom = robot, top, bottom
        self.heights = {o.name: o.size[2] for o in run.scene.objects if o.kind == "block"}
        self.halves = {o.name: np.asarray(o.size[:2]) / 2 for o in run.scene.objects if o.kind == "block"}

    def score(self, result) -> Score:
        from skilldsl.sim import scoring

        top, bottom = scoring.object_pose(self.robot, self.top), scoring.object_pose(self.robot, self.bottom)
        offset = np.abs(top.position[:2] - bottom.position[:2])
        on_top = bool(np.all(offset < self.halves[self.bottom]))
        resting = abs(top.position[2] - bottom.position[2] - self.heights[self.bottom]) < 0.005
        upright = scoring.tilt_deg(top) < 10.0
        held = self.robot.holding()
        success = on_top and resting and upright and not held
        summary = (f"{self.top} rests on {self.bottom}" if success else
                   f"{self.top} is not on {self.bottom}: off by {offset.max() * 100:.1f} cm, "
                   f"{(top.position[2] - bottom.position[2]) * 100:.1f} cm above its bottom"
                   + (", still held" if held else ""))
        return Score(success, summary, {"offset_m": offset.round(4).tolist(),
                                        "height_m": round(float(top.position[2]), 4), "held": held})


def register(registry) -> None:
    registry.scorer("blocks_stacked", BlocksStacked, options=(Param("top", ("str",)), Param("bottom", ("str",))),
                    doc="block top rests on block bottom, released and upright")
