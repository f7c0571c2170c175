"""The behaviour every :class:`skilldsl.robot.Robot` must show, as one reusable check.

Call ``check_robot_contract(robot)`` from a test with a freshly made robot whose TCP can move a few
centimetres from its start pose and whose gripper is free. Tolerances are parameters so that a physical
simulation (tracking through IK) can pass with realistic bounds.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from skilldsl.demos import Trajectory
from skilldsl.geometry import Pose
from skilldsl.robot import CameraFrame, MarkerObservation, MotionRefused, MotionStatus, Robot


def straight_trajectory(start: Pose, goal: Pose, duration: float, dt: float, gripper: float) -> Trajectory:
    """A smoothstep (3s^2 - 2s^3) line from ``start`` to ``goal``: independent of skilldsl's own generators."""
    t = np.arange(0.0, duration + dt / 2, dt)
    s = t / duration
    s = 3 * s**2 - 2 * s**3
    position = start.position + s[:, None] * (goal.position - start.position)
    delta = (start.rotation.inv() * goal.rotation).as_rotvec()
    quaternion = (start.rotation * Rotation.from_rotvec(s[:, None] * delta)).as_quat()
    return Trajectory(t, position, quaternion, np.full(t.shape, gripper))


def _advance_until(robot: Robot, done, limit_s: float) -> None:
    deadline = robot.time + limit_s
    while not done() and robot.time < deadline:
        robot.advance(robot.control_period)


def check_robot_contract(robot: Robot, position_tol: float = 1e-3, angle_tol_deg: float = 0.5,
                         offset=(0.0, 0.03, 0.02), settle_s: float = 2.0) -> None:
    """Assert the Robot interface contract on ``robot`` (raises AssertionError on the first violation)."""
    assert isinstance(robot, Robot)
    assert robot.control_period > 0

    # clock: advance moves the robot's time by exactly the requested amount
    t0 = robot.time
    robot.advance(3 * robot.control_period)
    assert abs(robot.time - (t0 + 3 * robot.control_period)) < 1e-6, "advance must move the clock"

    start = robot.tcp_pose()
    assert isinstance(start, Pose) and isinstance(robot.home_pose, Pose)
    opening = robot.gripper_opening()
    assert 0.0 <= opening <= 1.0
    assert robot.holding() in (True, False)

    # a trajectory to a nearby, slightly rotated pose is tracked and ends in SUCCEEDED at the goal
    goal = start.translated(offset, frame="world").rotated([0, 0, 1], np.radians(10.0), frame="local")
    trajectory = straight_trajectory(start, goal, 1.0, robot.control_period, opening)
    robot.execute(trajectory)
    assert robot.motion().status is MotionStatus.RUNNING, "execute must start a motion"
    robot.advance(0.5)
    middle = robot.tcp_pose()
    assert 0.1 < np.linalg.norm(middle.position - start.position) / np.linalg.norm(offset) < 0.9, \
        "half-way through a motion the TCP must be between start and goal"
    _advance_until(robot, lambda: robot.motion().status is not MotionStatus.RUNNING, 0.5 + settle_s)
    assert robot.motion().status is MotionStatus.SUCCEEDED, robot.motion().message
    distance, angle = robot.tcp_pose().distance_to(goal)
    assert distance < position_tol and angle < angle_tol_deg, (distance, angle)

    # stop halts a motion: status IDLE and the TCP stays put
    back = straight_trajectory(robot.tcp_pose(), start, 1.0, robot.control_period, opening)
    robot.execute(back)
    robot.advance(0.4)
    robot.stop()
    assert robot.motion().status is MotionStatus.IDLE, "stop must leave the motion IDLE"
    frozen = robot.tcp_pose()
    robot.advance(0.5)
    moved, turned = robot.tcp_pose().distance_to(frozen)
    assert moved < max(position_tol, 1e-3) and turned < max(angle_tol_deg, 0.5), "TCP moved after stop"

    # a trajectory with non-finite values is refused and nothing moves
    before = robot.tcp_pose()
    bad_position = trajectory.position.copy()
    bad_position[len(bad_position) // 2] = np.nan
    try:
        robot.execute(Trajectory(trajectory.t, bad_position, trajectory.quaternion, trajectory.gripper))
    except MotionRefused as refusal:
        assert str(refusal), "a refusal must say why"
    else:
        raise AssertionError("a trajectory with NaN positions must raise MotionRefused")
    robot.advance(0.2)
    assert robot.tcp_pose().distance_to(before)[0] < max(position_tol, 1e-3)

    # gripper: closing and opening are motions that end at the commanded opening (nothing to grasp here)
    robot.set_gripper(0.0)
    _advance_until(robot, lambda: robot.motion().status is not MotionStatus.RUNNING, settle_s)
    assert robot.motion().status is MotionStatus.SUCCEEDED
    assert robot.gripper_opening() < 0.05 and not robot.holding()
    robot.set_gripper(1.0)
    _advance_until(robot, lambda: robot.motion().status is not MotionStatus.RUNNING, settle_s)
    assert robot.gripper_opening() > 0.95

    # perception, camera and wrench have the documented types
    markers = robot.observe_markers()
    assert isinstance(markers, dict)
    for marker_id, observation in markers.items():
        assert isinstance(marker_id, int) and isinstance(observation, MarkerObservation)
        assert observation.marker_id == marker_id and isinstance(observation.pose, Pose)
    frame = robot.camera_frame()
    assert frame is None or isinstance(frame, CameraFrame)
    wrench = np.asarray(robot.wrench())
    assert wrench.shape == (6,) and np.all(np.isfinite(wrench))
