"""The wiping cell as a scene: the wiper on the flange, cubes scattered over the rows' band, the painted target
zone, scored by :class:`~skilldsl.wiping.scoring.PartsInZone` (docs/scenes.md, docs/wiping.md).

:func:`wiping_scene` writes the scene of a :class:`~skilldsl.wiping.plan.WipePlan`: the parts scattered over
the band the rows sweep (clear of the start and end lines), the zone painted beyond the end line, the arm
starting with the tool pointing down over the table. ``tasks/scenes/wipe_table.yaml`` is the scene of the
task's default plan (``python -m skilldsl.wiping.scene`` prints it); the campaign builds one per episode.
The cubes are bright red so that perception (:mod:`skilldsl.wiping.perception`) finds them in the wrist
camera's images.
"""

from __future__ import annotations

import sys

import numpy as np

from skilldsl.scenes.fixtures import (
    ComponentSpec,
    ContactSpec,
    PatchSpec,
    PhysicsSpec,
    RegionSpec,
    ScatterSpec,
    StartSpec,
    ToolSpec,
    WeldSpec,
)
from skilldsl.scenes.spec import SceneSpec
from skilldsl.wiping.plan import WipePlan
from skilldsl.wiping.tool import PAD_OFFSET

CUBE_SIZE = 0.02
#: The pose a wiping episode starts in: the tool pointing down 19 cm over the table at (0.31, 0, 0), its bar
#: across +x (independent of the robot's home pose, which serves perception tasks). The robot file's ``wiping``
#: posture gives the joint angles (the xArm6's are where this pose comes from); without one the IK solves it
#: from home.
START = StartSpec((0.3133, 0.0, 0.1942), quaternion=(1.0, 0.0, 0.0, 0.0), posture="wiping")
#: The wiper: a bar 12 cm long across the wiping direction with a soft pad (10 N at 3 mm), its pad face 3.5 cm
#: beyond the TCP (:data:`~skilldsl.wiping.tool.PAD_OFFSET`)
WIPER = ToolSpec("wiper", "block", mount=PAD_OFFSET - 0.025, size=(0.03, 0.12, 0.025), mass=0.1, friction=0.3,
                 color=(0.2, 0.6, 0.9, 1.0), contact=ContactSpec(3000.0, 150.0), weld=WeldSpec(2000.0))
ZONE_DEPTH = 0.12
#: The force loop was tuned on 10 solver iterations with one pass over the joints and motors a step: the pour
#: cell's cheaper 5 with 4 passes make the arm stiffer against the table (a pushed dev episode's force RMS error
#: 0.65 -> 2.95 N, its largest error 6 -> 32 N; docs/performance.md, issue 29). Physics is a quarter of a
#: wiping episode's time, so the cell keeps them.
PHYSICS = PhysicsSpec(solver_iterations=10, joint_iterations=1)
PARTS = "part"


def wiping_scene(plan: WipePlan, parts: int = 12, name: str = "wipe_table") -> SceneSpec:
    """The cell of ``plan`` with ``parts`` cubes at least 3 cm apart (see the module docstring)."""
    margin = 0.03
    length = float(np.linalg.norm(np.subtract(plan.end, plan.start)))
    band = (plan.rows - 1) * plan.spacing + 0.06
    region = RegionSpec(tuple(plan.start), tuple(plan.end), (0.06, length - margin - CUBE_SIZE), (-0.03, band - 0.03))
    first, last = plan.row_points(0)[1], plan.row_points(plan.rows - 1)[1]
    centre = (first + last) / 2 + (plan.zone_margin + ZONE_DEPTH / 2) * plan.direction
    yaw = float(np.degrees(np.arctan2(plan.direction[1], plan.direction[0])))
    zone = PatchSpec("zone", _rounded(centre[:2]), (ZONE_DEPTH, round(band + 0.1, 6)), round(yaw, 6))
    scorer = ComponentSpec("parts_in_zone", {"parts": PARTS, "end": list(plan.end),
                                             "direction": [float(v) for v in plan.direction[:2]],
                                             "margin": plan.zone_margin})
    return SceneSpec(name, start=START, tool=WIPER, patches=(zone,),
                     scatter=(ScatterSpec(PARTS, parts, region, size=CUBE_SIZE, min_gap=0.03),),
                     physics=PHYSICS, settle_s=0.2, scorer=scorer)


def _rounded(values) -> tuple[float, ...]:
    """Positions of visual-only things written to 0.1 um (nothing simulated depends on them)."""
    return tuple(round(float(v), 7) for v in values)


def main() -> int:
    """Print the scene of the task's default plan (tasks/scenes/wipe_table.yaml holds it)."""
    from skilldsl.scenes.file import scene_yaml

    sys.stdout.write(scene_yaml(wiping_scene(WipePlan((0.32, -0.08), (0.52, -0.08), 3, 0.08))))
    return 0


if __name__ == "__main__":
    sys.exit(main())
