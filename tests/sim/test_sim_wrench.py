"""The wrist F/T sensor: gravity/tool compensated, exact against known external forces and table contact."""

import numpy as np
import pybullet as p
from sim_helpers import WORK_Q, above, move_to, run

from skilldsl.robot import MotionStatus
from skilldsl.sim.robot import PyBulletRobot, RobotConfig


def _quiet_robot() -> PyBulletRobot:
    return PyBulletRobot(config=RobotConfig(force_noise=0.0, torque_noise=0.0), q0=WORK_Q)


def test_wrench_is_about_zero_at_rest_in_several_orientations():
    robot = _quiet_robot()
    try:
        start = robot.tcp_pose()
        for pose in (start, start.rotated([0, 1, 0], np.radians(40)), start.rotated([1, 0, 0], np.radians(-35))):
            assert move_to(robot, pose, 1.5).status is MotionStatus.SUCCEEDED
            robot.advance(0.3)
            wrench = robot.wrench()
            # uncompensated, the tool's 0.75 kg would read 7.4 N
            assert np.linalg.norm(wrench[:3]) < 0.3, wrench
            assert np.linalg.norm(wrench[3:]) < 0.03, wrench
    finally:
        robot.close()


def test_noise_has_the_configured_spread(empty_robot):
    readings = np.array([empty_robot.wrench() for _ in range(400)])
    assert 0.03 < readings[:, :3].std(axis=0).mean() < 0.07     # configured 0.05 N
    assert np.abs(readings[:, :3].mean(axis=0)).max() < 0.2


def test_a_known_external_force_is_read_back():
    robot = _quiet_robot()
    try:
        robot.advance(0.2)
        force = np.array([3.0, -2.0, -10.0])
        arm, client = robot.arm, robot.world.client
        applied = []

        def push(r) -> None:      # PyBullet clears external forces after each step: apply before every one
            applied.append(p.getLinkState(arm.body, arm.joints.flange_link, physicsClientId=client)[0])
            p.applyExternalForce(arm.body, arm.joints.flange_link, force.tolist(), applied[-1], p.WORLD_FRAME,
                                 physicsClientId=client)

        robot.add_step_callback(push, every="physics")
        robot.advance(1.0)
        com = applied[-1]
        wrench = robot.wrench()
        lever = np.asarray(com) - robot.arm.flange_pose().position
        np.testing.assert_allclose(wrench[:3], force, atol=0.3)
        np.testing.assert_allclose(wrench[3:], np.cross(lever, force), atol=0.03)
    finally:
        robot.close()


def _contact_force_on_robot(robot) -> np.ndarray:
    """Total force [N] the table applies to the tool (normal + friction), from the contact solver."""
    total = np.zeros(3)
    tool = set(robot.arm.tool_links())
    for c in p.getContactPoints(bodyA=robot.arm.body, bodyB=robot.world.table, physicsClientId=robot.world.client):
        if c[3] not in tool:
            continue      # the arm's base stands on the table: not seen by the wrist sensor
        # c[7] is the contact normal on B pointing towards A; friction directions c[11], c[13]
        total += c[9] * np.asarray(c[7]) + c[10] * np.asarray(c[11]) + c[12] * np.asarray(c[13])
    return total


def test_pressing_down_on_the_table_reads_the_contact_force():
    robot = _quiet_robot()
    try:
        robot.set_gripper(0.0)
        run(robot)
        assert move_to(robot, above(0.35, 0.0, 0.06), 2.0, gripper=0.0).status is MotionStatus.SUCCEEDED
        tip = min(p.getAABB(robot.arm.body, link, physicsClientId=robot.world.client)[0][2]
                  for link in robot.arm.joints.finger_links)
        press = above(0.35, 0.0, 0.06 - tip - 0.006)     # fingertips (AABB with ~1 mm margin) 5 mm into the table
        move_to(robot, press, 2.0, gripper=0.0)
        robot.advance(0.3)
        expected = _contact_force_on_robot(robot)        # ground truth from the contact solver
        wrench = robot.wrench()
        assert expected[2] > 3.0, "the fingertips must press on the table"
        assert wrench[2] > 3.0, "the table pushes the tool up: Fz > 0"
        np.testing.assert_allclose(wrench[:3], expected, atol=0.05 * np.linalg.norm(expected) + 0.3)
    finally:
        robot.close()


def test_the_force_alone_is_the_wrenchs_force_to_the_bit_noise_stream_included():
    """``force()`` skips the torques; it must give what ``wrench()[:3]`` gives and leave the sensor's noise
    stream where ``wrench()`` leaves it, so a task's runs do not depend on which of the two it reads."""
    pairs = []
    for read_force_first in (True, False):
        with PyBulletRobot(seed=3, q0=WORK_Q) as robot:
            robot.advance(0.2)
            robot.tare = np.array([0.1, -0.2, 0.3, 0.0, 0.0, 0.0])
            readings = []
            for _ in range(5):
                robot.advance(0.02)
                readings.append(robot.force() if read_force_first else robot.wrench()[:3])
                readings.append(robot.wrench())
            pairs.append(readings)
    by_force, by_wrench = pairs
    for a, b in zip(by_force[0::2], by_wrench[0::2], strict=True):
        assert np.array_equal(a, b)
    for a, b in zip(by_force[1::2], by_wrench[1::2], strict=True):
        assert np.array_equal(a, b)       # the wrench read after it drew the same noise
    assert len({tuple(r) for r in by_force[0::2]}) == 5        # noisy readings, not one value
