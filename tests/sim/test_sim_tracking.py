"""Cartesian tracking through IK: the measured TCP follows minimum-jerk lines and circles closely."""

import numpy as np
from robot_contract import check_robot_contract
from sim_helpers import circle, line

from skilldsl.robot import MotionStatus


def _track(robot, trajectory):
    robot.execute(trajectory)
    errors = []
    while robot.motion().status is MotionStatus.RUNNING:
        robot.advance(robot.control_period)
        errors.append(robot.tracking_error)
    return robot.motion(), np.array(errors)


def test_ten_second_min_jerk_line_is_tracked_within_5_mm_and_2_deg(empty_robot):
    start = empty_robot.tcp_pose()
    goal = start.translated([0.15, 0.2, -0.1], frame="world").rotated([1, 0, 0], np.radians(30), frame="world")
    state, errors = _track(empty_robot, line(start, goal, 10.0))
    assert state.status is MotionStatus.SUCCEEDED, state.message
    assert errors[:, 0].max() < 0.005 and errors[:, 1].max() < 2.0
    # measured, independently of the robot's own bookkeeping: the final pose is the goal
    distance, angle = empty_robot.tcp_pose().distance_to(goal)
    assert distance < 0.002 and angle < 0.5
    assert empty_robot.time >= 10.0


def test_ten_second_circle_is_tracked_within_5_mm(empty_robot):
    start = empty_robot.tcp_pose()
    samples = []
    empty_robot.add_step_callback(lambda r: samples.append(r.tcp_pose().position))
    state, errors = _track(empty_robot, circle(start, 0.08, 10.0))
    assert state.status is MotionStatus.SUCCEEDED, state.message
    assert errors[:, 0].max() < 0.005 and errors[:, 1].max() < 2.0
    # the measured path is a circle of radius 8 cm around (start - 8 cm x), in the start's plane
    points = np.array(samples)
    centre = start.position - [0.08, 0.0, 0.0]
    radii = np.linalg.norm(points[:, :2] - centre[:2], axis=1)
    assert np.abs(radii - 0.08).max() < 0.005
    assert np.abs(points[:, 2] - start.position[2]).max() < 0.005


def test_pybullet_robot_satisfies_the_robot_contract(empty_robot):
    check_robot_contract(empty_robot, position_tol=2e-3, angle_tol_deg=0.5)


def test_the_tracking_checks_tcp_state_is_the_tcp_pose_to_rounding(empty_robot):
    arm, rng = empty_robot.arm, np.random.default_rng(2)
    q0 = arm.joint_state()[0]
    for _ in range(20):
        arm.reset(q0 + rng.uniform(-0.4, 0.4, q0.shape))
        position, quaternion = arm.tcp_state()
        pose = arm.tcp_pose()
        np.testing.assert_allclose(position, pose.position, atol=1e-12)
        np.testing.assert_allclose(np.asarray(quaternion) / np.linalg.norm(quaternion), pose.quaternion, atol=1e-12)
    arm.reset(q0)
