"""The robot-independent safety checks of a trajectory, before any arm moves.

:func:`check_cartesian` refuses (raises :class:`~skilldsl.robot.base.MotionRefused` with a message that says
what and where) a trajectory that

* is empty, has non-finite values or times that do not increase;
* starts away from the current TCP pose (a jump the arm would have to make at once);
* leaves the cell's workspace box, or comes closer to the robot's base column than ``min_radius`` (at a
  sample or between two, along the straight segment the controller interpolates);
* asks for more than the Cartesian speed limits (linear [m/s], angular [rad/s]).

They need nothing of the arm but its current TCP pose, so the simulated cell (:mod:`skilldsl.sim.safety`,
which adds reachability and joint speeds through its kinematics) and a real arm's driver
(:mod:`skilldsl.xarm`) run the same checks with the same messages.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from skilldsl.demos import Trajectory
from skilldsl.geometry import Pose, angle_between_deg
from skilldsl.robot.base import MotionRefused, check_trajectory_shape


@dataclass(frozen=True)
class SafetyLimits:
    """Limits of a cell. Positions in the base frame [m], speeds [m/s] and [rad/s]."""

    workspace_min: tuple[float, float, float] = (0.12, -0.55, -0.01)
    workspace_max: tuple[float, float, float] = (0.80, 0.55, 0.70)
    min_radius: float = 0.15              # TCP distance from the base's vertical axis [m]
    max_linear_speed: float = 0.6
    max_angular_speed: float = 3.0
    joint_speed_fraction: float = 0.8     # of the arm's rated joint speeds
    max_start_offset: float = 0.02        # first pose vs current TCP [m]
    max_start_angle_deg: float = 10.0
    ik_position_tol: float = 0.002        # [m]
    ik_angle_tol_deg: float = 1.0
    plan_period: float = 0.04             # joint plan sample period [s]


def check_cartesian(trajectory: Trajectory, tcp_now: Pose, limits: SafetyLimits) -> None:
    """Refuse ``trajectory`` unless its shape, start, workspace and Cartesian speeds are within ``limits``."""
    check_shape(trajectory)
    check_start(trajectory, tcp_now, limits)
    check_workspace(trajectory, limits)
    check_cartesian_speed(trajectory, limits)


def check_shape(trajectory: Trajectory) -> None:
    try:
        check_trajectory_shape(trajectory)
    except MotionRefused as refusal:
        raise MotionRefused(f"refused: {refusal}", "the trajectory is not one a robot can run",
                            detail=str(refusal)) from None


def check_start(trajectory: Trajectory, tcp_now: Pose, limits: SafetyLimits) -> None:
    distance, angle = trajectory.start.distance_to(tcp_now)
    if distance > limits.max_start_offset or angle > limits.max_start_angle_deg:
        detail = (f"{distance * 100:.1f} cm / {angle:.1f} deg away; limit {limits.max_start_offset * 100:.1f} cm / "
                  f"{limits.max_start_angle_deg:.0f} deg")
        raise MotionRefused(
            f"refused: the trajectory starts {distance * 100:.1f} cm / {angle:.1f} deg away from the current "
            f"TCP pose (limit {limits.max_start_offset * 100:.1f} cm / {limits.max_start_angle_deg:.0f} deg)",
            "the path starts away from the TCP", 0.0, detail)


def check_workspace(trajectory: Trajectory, limits: SafetyLimits) -> None:
    """Every sample inside the box, and every straight segment between samples (what the controller
    interpolates) outside the column around the base axis: the box is convex, the column's outside is not,
    so two allowed samples can have a segment that cuts through the column."""
    low, high = np.asarray(limits.workspace_min), np.asarray(limits.workspace_max)
    pos = trajectory.position
    outside = np.any((pos < low) | (pos > high), axis=1) | (np.hypot(pos[:, 0], pos[:, 1]) < limits.min_radius)
    if np.any(outside):
        i = int(np.argmax(outside))
        _refuse_outside(trajectory.t[i] - trajectory.t[0], pos[i], limits)
    closest, fraction = _closest_to_axis(pos)
    if closest.size and np.min(closest) < limits.min_radius:
        k = int(np.argmin(closest))
        point = pos[k] + fraction[k] * (pos[k + 1] - pos[k])
        when = trajectory.t[k] + fraction[k] * (trajectory.t[k + 1] - trajectory.t[k]) - trajectory.t[0]
        _refuse_outside(when, point, limits)


def _closest_to_axis(pos: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For each segment between consecutive positions (N, 3): its smallest distance from the z axis [m] and
    where along it (0..1) that is."""
    a, b = pos[:-1, :2], pos[1:, :2]
    d = b - a
    length2 = np.einsum("ij,ij->i", d, d)
    fraction = np.clip(-np.einsum("ij,ij->i", a, d) / np.where(length2 > 0, length2, 1.0), 0.0, 1.0)
    return np.linalg.norm(a + fraction[:, None] * d, axis=1), fraction


def _refuse_outside(when: float, point: np.ndarray, limits: SafetyLimits) -> None:
    where = ", ".join(f"{v:.3f}" for v in point)
    raise MotionRefused(
        f"refused: the trajectory leaves the workspace at t={when:.2f} s "
        f"(TCP at [{where}] m; box {list(limits.workspace_min)} .. {list(limits.workspace_max)} m, "
        f"at least {limits.min_radius:.2f} m from the base axis)", "the path leaves the workspace", float(when),
        f"TCP at [{where}] m")


def check_cartesian_speed(trajectory: Trajectory, limits: SafetyLimits) -> None:
    if len(trajectory) < 2:
        return
    dt = np.diff(trajectory.t)
    linear = np.linalg.norm(np.diff(trajectory.position, axis=0), axis=1) / dt
    # the relative angles in numpy (scipy's Rotation costs more per call than the arithmetic: a streamed
    # two-sample segment is checked every control step)
    quaternion = trajectory.quaternion
    angular = np.radians(angle_between_deg(quaternion[:-1], quaternion[1:])) / dt
    for name, speed, limit, unit in (("linear", linear, limits.max_linear_speed, "m/s"),
                                     ("angular", angular, limits.max_angular_speed, "rad/s")):
        if np.max(speed) > limit:
            i = int(np.argmax(speed))
            when = trajectory.t[i] - trajectory.t[0]
            raise MotionRefused(f"refused: too fast: {name} TCP speed {speed[i]:.2f} {unit} at t={when:.2f} s "
                                f"(limit {limit:.2f} {unit})", f"the path is too fast for the TCP ({name} speed)",
                                float(when), f"{speed[i]:.2f} {unit}, limit {limit:.2f} {unit}")
