"""Trajectories and motion helpers for the simulated-cell tests (independent of skilldsl's encoders)."""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from skilldsl.demos import Trajectory
from skilldsl.geometry import Pose
from skilldsl.robot import MotionState, MotionStatus

#: A working configuration: TCP at (0.313, 0, 0.194) m pointing down, elbow up (tests start here rather than at
#: the home pose, which is the cell's observation pose and may move).
WORK_Q = np.array([0.0, -0.55, -0.55, 0.0, 1.1, 0.0])
#: Gripper pointing straight down (TCP z along -z of the base), fingers closing along the base y axis.
DOWN = np.array([1.0, 0.0, 0.0, 0.0])


def min_jerk(s: np.ndarray) -> np.ndarray:
    """Minimum-jerk phase 10 s^3 - 15 s^4 + 6 s^5 for s in [0, 1]."""
    return 10 * s**3 - 15 * s**4 + 6 * s**5


def line(start: Pose, goal: Pose, duration: float, gripper: float = 1.0, dt: float = 0.02) -> Trajectory:
    """Minimum-jerk straight line with a SLERP'd orientation, sampled every ``dt``."""
    t = np.arange(0.0, duration + dt / 2, dt)
    s = min_jerk(t / duration)
    position = start.position + s[:, None] * (goal.position - start.position)
    delta = (start.rotation.inv() * goal.rotation).as_rotvec()
    quaternion = (start.rotation * Rotation.from_rotvec(s[:, None] * delta)).as_quat()
    return Trajectory(t, position, quaternion, np.full(t.shape, gripper))


def circle(center_start: Pose, radius: float, duration: float, dt: float = 0.02) -> Trajectory:
    """A full horizontal circle of ``radius`` starting (and ending) at ``center_start``, min-jerk timed."""
    t = np.arange(0.0, duration + dt / 2, dt)
    angle = 2 * np.pi * min_jerk(t / duration)
    offset = radius * np.column_stack([np.cos(angle) - 1.0, np.sin(angle), np.zeros_like(angle)])
    quaternion = np.tile(center_start.quaternion, (len(t), 1))
    return Trajectory(t, center_start.position + offset, quaternion, np.ones_like(t))


def run(robot, trajectory: Trajectory | None = None, limit_s: float = 30.0) -> MotionState:
    """Execute ``trajectory`` (or wait for the current motion) until it is no longer RUNNING."""
    if trajectory is not None:
        robot.execute(trajectory)
    deadline = robot.time + limit_s
    while robot.motion().status is MotionStatus.RUNNING and robot.time < deadline:
        robot.advance(robot.control_period)
    return robot.motion()


def move_to(robot, goal: Pose, duration: float, gripper: float | None = None) -> MotionState:
    """Min-jerk line from the current TCP pose to ``goal`` keeping (or setting) the gripper opening."""
    opening = robot.gripper_opening() if gripper is None else gripper
    return run(robot, line(robot.tcp_pose(), goal, duration, opening))


def above(x: float, y: float, z: float) -> Pose:
    """TCP pose at (x, y, z) pointing down."""
    return Pose([x, y, z], DOWN)
