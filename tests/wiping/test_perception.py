"""table_clear()'s perception: red parts found in a wrist-camera image where they really are."""

import numpy as np
import pytest

pytest.importorskip("pybullet")

from skilldsl.nodes.primitives import min_jerk_line  # noqa: E402
from skilldsl.robot.base import MotionStatus  # noqa: E402
from skilldsl.sim import PyBulletRobot, scoring  # noqa: E402
from skilldsl.wiping.perception import detect_parts, part_mask  # noqa: E402
from skilldsl.wiping.plan import WipePlan  # noqa: E402
from skilldsl.wiping.scene import PARTS, wiping_scene  # noqa: E402


def test_mask_keeps_red_only():
    rgb = np.array([[[230, 20, 20], [158, 140, 115], [50, 150, 230], [240, 240, 240]]], dtype=np.uint8)
    assert part_mask(rgb).tolist() == [[True, False, False, False]]


def test_every_part_is_seen_from_the_lookout_within_5_mm():
    plan = WipePlan((0.48, -0.12), (0.48, 0.10), rows=3)        # the rotated set-up of experiment 3
    robot = PyBulletRobot(wiping_scene(plan, parts=10), seed=4)
    try:
        robot.execute(min_jerk_line(robot.tcp_pose(), plan.lookout(), 3.0))
        while robot.motion().status is MotionStatus.RUNNING:
            robot.advance(0.02)
        seen = detect_parts(robot.camera_frame())
        truth = scoring.body_positions(robot, robot.scene.groups[PARTS])
        assert len(seen) == len(truth) == 10
        gaps = [np.min(np.linalg.norm(truth[:, :2] - s[:2], axis=1)) for s in seen]
        assert max(gaps) < 0.005
        assert not plan.in_zone(seen).any()       # scattered in the rows' band, none in the zone yet
    finally:
        robot.close()


def test_table_clear_is_false_until_every_part_is_in_the_zone():
    import pybullet as p

    from skilldsl.nodes.context import RunContext
    from skilldsl.wiping.actions import table_clear
    from skilldsl.wiping.state import get_state

    plan = WipePlan((0.32, -0.08), (0.52, -0.08), rows=3)
    robot = PyBulletRobot(wiping_scene(plan, parts=6), seed=2)
    try:
        robot.execute(min_jerk_line(robot.tcp_pose(), plan.lookout(), 3.0))
        while robot.motion().status is MotionStatus.RUNNING:
            robot.advance(0.02)
        context = RunContext(robot)
        get_state(context).start_pass(plan)
        assert not table_clear(context.environment())
        assert context.read("wipe_parts_left") == 6
        # test set-up (not control): put the parts where a finished wipe leaves them, just beyond the end line
        for k, body in enumerate(robot.scene.groups[PARTS]):
            xy = np.array(plan.end) + [0.03, -0.02 + 0.035 * k]
            p.resetBasePositionAndOrientation(body, [*xy, 0.01], [0, 0, 0, 1], physicsClientId=robot.world.client)
        robot.advance(0.2)
        assert table_clear(context.environment())
        assert context.read("wipe_parts_left") == 0
    finally:
        robot.close()
