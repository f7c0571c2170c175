"""Demonstrations of the three wiping skills by the virtual teacher, recorded on the simulated arm.

The teacher guides the arm (no wiper, so nothing touches) along the motions of the paper's three skills in a
canonical setting (wiping along +x near the middle of the table), each time a little differently (duration,
path shape, tremor), and the robot's TCP is recorded (:func:`skilldsl.teaching.record`):

* ``wipe_reach`` (skill 1): from above the end of a row, up over the parts and down to just above the start
  of the next row (pad 1 cm over the table);
* ``wipe_leave`` (skill 2): from the pad on the table, lift off up and a little back;
* ``wipe`` (skill 3): the pad along the table from the row's start to its end (the force comes from the
  controller, not from the demonstration).

``python -m skilldsl.wiping.teach [skills_root]`` writes ``<root>/<skill>/skill.yaml`` and ``demos/*.csv``.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from skilldsl.demos import save_demo
from skilldsl.geometry import Pose
from skilldsl.nodes.primitives import min_jerk_line
from skilldsl.robot.base import MotionStatus
from skilldsl.teaching import record, via_point_motion
from skilldsl.wiping.plan import WipePlan

DEMOS = 3
SKILL_YAML = """name: {name}
description: "{description}"
encoder: rdmp
encoders:
  rdmp: {{n_basis: 40}}
"""
DESCRIPTIONS = {
    "wipe_reach": "skill 1 of table wiping: over the parts to the start of a row (run with shape_scale (1, 2))",
    "wipe_leave": "skill 2 of table wiping: lift the wiper off the table",
    "wipe": "skill 3 of table wiping: the in-plane wiping stroke (force control adds the contact)",
}


def _canonical() -> WipePlan:
    return WipePlan((0.32, -0.04), (0.52, -0.04), rows=2, spacing=0.08)


def plans(rng: np.random.Generator) -> dict[str, list]:
    """The teacher's planned motions per skill: lists of :class:`~skilldsl.demos.Trajectory`."""
    plan = _canonical()
    out: dict[str, list] = {"wipe_reach": [], "wipe_leave": [], "wipe": []}
    for _ in range(DEMOS):
        jitter = rng.normal(0.0, 0.004, 3) * [1, 1, 0]
        # skill 1: above the end of row 0 -> over the parts -> just above the start of row 1
        a = plan.leave(0).translated(jitter, frame="world")
        b = plan.approach(1)
        lift = rng.uniform(0.035, 0.05)
        mid = Pose((a.position + b.position) / 2 + [0, 0, lift], a.quaternion)
        out["wipe_reach"].append(via_point_motion([a, mid, b], rng.uniform(2.6, 3.4), tremor_m=3e-4, rng=rng))
        # skill 2: pad on the table at the end of row 0 -> lifted and back
        s = plan.pad_pose(plan.row_points(0)[1])
        g = plan.leave(0)
        up = Pose(s.position + [0.0, 0.0, rng.uniform(0.02, 0.03)], s.quaternion)
        out["wipe_leave"].append(via_point_motion([s, up, g], rng.uniform(1.6, 2.2), tremor_m=3e-4, rng=rng))
        # skill 3: the stroke along row 0
        start, end = plan.row_points(0)
        sway = Pose((start + end) / 2 + [0.0, rng.normal(0.0, 0.003), 0.0], plan.orientation)
        stroke = [plan.pad_pose(start), plan.pad_pose(sway.position), plan.pad_pose(end)]
        out["wipe"].append(via_point_motion(stroke, rng.uniform(4.5, 5.5), tremor_m=2e-4, rng=rng))
    return out


def _move_to(robot, pose: Pose) -> None:
    robot.execute(min_jerk_line(robot.tcp_pose(), pose, 2.0))
    while robot.motion().status is MotionStatus.RUNNING:
        robot.advance(0.02)


def record_demos(root: Path, seed: int = 0) -> dict[str, list[Path]]:
    """Teach the three skills on a fresh simulated arm (the xArm6) and write them under ``root``."""
    from skilldsl.scenes.spec import SceneSpec
    from skilldsl.sim import PyBulletRobot
    from skilldsl.wiping.scene import START

    rng = np.random.default_rng([seed, 6])
    written: dict[str, list[Path]] = {}
    with PyBulletRobot(SceneSpec("teaching", start=START), seed=seed) as robot:   # no wiper: nothing touches
        for name, motions in plans(rng).items():
            folder = Path(root) / name
            (folder / "demos").mkdir(parents=True, exist_ok=True)
            (folder / "skill.yaml").write_text(SKILL_YAML.format(name=name, description=DESCRIPTIONS[name]))
            written[name] = []
            for k, motion in enumerate(motions):
                _move_to(robot, motion.start)
                path = folder / "demos" / f"demo_{k}.csv"
                save_demo(record(robot, motion), path)
                written[name].append(path)
    return written


if __name__ == "__main__":
    for skill, files in record_demos(Path(sys.argv[1] if len(sys.argv) > 1 else "skills")).items():
        print(skill, len(files), "demonstrations")
