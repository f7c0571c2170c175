"""Blocking Cartesian motions of the peg for scripts outside the tree: calibration and the blind baseline.

The task's tree does the same with the ``peg_move`` skill and the runtime; these helpers step a robot
directly at its control period, with the same contact test as the tree (``|f| > h1`` checked once per
control period, after the robot advanced), so that data collected here matches what the tree's ``predict``
sees.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from skilldsl.geometry import Pose
from skilldsl.nodes.primitives import min_jerk_line
from skilldsl.robot.base import MotionStatus, Robot


class MotionFailed(RuntimeError):
    """A scripted motion did not complete."""


def move(robot: Robot, goal: Pose, duration: float | None = None) -> None:
    """Move the TCP to ``goal`` on a straight minimum-jerk line (``duration`` [s], default from the speed
    limits) and wait until the robot reports success; raises :class:`MotionFailed` otherwise."""
    robot.execute(min_jerk_line(robot.tcp_pose(), goal, duration, robot.control_period))
    while robot.motion().status is MotionStatus.RUNNING:
        robot.advance(robot.control_period)
    state = robot.motion()
    if state.status is not MotionStatus.SUCCEEDED:
        raise MotionFailed(state.message or state.status.value)


def move_to_height(robot: Robot, z: float, duration: float | None = None) -> None:
    """Move the TCP vertically to height ``z`` [m]."""
    tcp = robot.tcp_pose()
    move(robot, tcp.translated([0.0, 0.0, z - tcp.position[2]], frame="world"), duration)


@dataclass(frozen=True)
class InsertionResult:
    """How one insertion ended: ``contact`` (|f| > h1 stopped it), the ``wrench`` and ``tcp`` pose read
    right after."""

    contact: bool
    wrench: np.ndarray
    tcp: Pose


def insert(robot: Robot, depth: float, duration: float, h1: float) -> InsertionResult:
    """Descend ``depth`` [m] in ``duration`` [s]; stop at the first control period where |f| > ``h1`` [N]."""
    start = robot.tcp_pose()
    robot.execute(min_jerk_line(start, start.translated([0.0, 0.0, -depth], frame="world"), duration,
                                robot.control_period))
    contact = False
    while robot.motion().status is MotionStatus.RUNNING:
        robot.advance(robot.control_period)
        if np.linalg.norm(robot.wrench()[:3]) > h1:
            robot.stop()
            contact = True
            break
    return InsertionResult(contact, np.asarray(robot.wrench(), dtype=float), robot.tcp_pose())
