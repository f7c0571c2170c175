"""Safety before motion in the simulated cell: a trajectory is checked and turned into a joint plan first.

:func:`plan_motion` refuses (raises :class:`~skilldsl.robot.base.MotionRefused` with a message that says what
and where) a trajectory that

* is empty, has non-finite values or times that do not increase;
* starts away from the current TCP pose (a jump the arm would have to make at once);
* leaves the cell's workspace box, or comes closer to the robot's base column than ``min_radius`` (at a
  sample or between two, along the straight segment the controller interpolates);
* asks for more than the Cartesian speed limits (linear [m/s], angular [rad/s]);
* is unreachable: inverse kinematics within the joint limits (solved sequentially at the plan rate, seeded
  with the current joints) does not land on the pose, as checked by forward kinematics;
* needs joint speeds above ``joint_speed_fraction`` of the arm's rated speeds.

The first four are the robot-independent checks of :mod:`skilldsl.robot.safety` (a real arm's driver runs
them too); the last two need the arm's kinematics. Otherwise it returns the :class:`JointPlan` the controller
then tracks, so what was checked is exactly what
runs. A diverging rollout (a learned policy that wanders off) is therefore refused before anything moves.
"""

from __future__ import annotations

from bisect import bisect_right
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

from skilldsl.demos import Trajectory
from skilldsl.geometry import Pose, quaternion_conjugate, quaternion_multiply, rotation_vector, slerp_rotation
from skilldsl.robot.base import MotionRefused
from skilldsl.robot.safety import SafetyLimits, check_cartesian
from skilldsl.sim.kinematics import ArmKinematics

#: up to this many query times, :meth:`CartesianPath.quaternions` interpolates pose by pose
_FEW_TIMES = 8


@dataclass(frozen=True)
class JointPlan:
    """Arm joint angles ``q`` (K, joints) [rad] at times ``t`` (K,) [s] from the motion's start, with the
    Cartesian ``trajectory`` they realise and the worst IK errors (position [m], angle [rad])."""

    t: np.ndarray
    q: np.ndarray
    trajectory: Trajectory
    ik_error: tuple[float, float]

    @property
    def duration(self) -> float:
        return float(self.t[-1])

    def joints_at(self, time: float) -> tuple[np.ndarray, np.ndarray]:
        """Linearly interpolated joint angles [rad] and the segment's joint speeds [rad/s] at ``time``."""
        times = self._times
        if time >= times[-1] or len(times) == 1:
            return self.q[-1], np.zeros(self.q.shape[1])
        k = min(max(bisect_right(times, time) - 1, 0), len(times) - 2)
        span = times[k + 1] - times[k]
        s = (time - times[k]) / span
        step = self._steps[k]
        return self.q[k] + s * step, step / span

    # The servo loop asks for the joints at every physics step: plain floats and per-segment differences
    # (the same arithmetic as on the arrays) spare numpy's per-call overhead.
    @cached_property
    def _times(self) -> list[float]:
        return self.t.tolist()

    @cached_property
    def _steps(self) -> np.ndarray:
        return np.diff(self.q, axis=0)


class CartesianPath:
    """Pose of a trajectory at any time: linear in position, SLERP in orientation (times from 0)."""

    def __init__(self, trajectory: Trajectory) -> None:
        self.t = trajectory.t - trajectory.t[0]
        self.position = trajectory.position
        self.gripper = trajectory.gripper
        self._q0 = trajectory.quaternion[0]
        self._quaternion = trajectory.quaternion
        self._times = self.t.tolist()
        self._rotations: dict[int, np.ndarray] = {}

    def positions(self, times: np.ndarray) -> np.ndarray:
        times = np.clip(times, 0.0, self.t[-1])
        return np.column_stack([np.interp(times, self.t, self.position[:, k]) for k in range(3)])

    def quaternions(self, times: np.ndarray) -> np.ndarray:
        if len(self.t) == 1:
            return np.tile(self._q0, (len(times), 1))
        if len(times) <= _FEW_TIMES:     # a streamed segment: scipy's set-up costs more than the few SLERPs
            return np.array([self.pose(time).quaternion for time in times])
        return self._slerp(np.clip(times, 0.0, self.t[-1])).as_quat()

    @cached_property
    def _slerp(self) -> Slerp:
        """scipy's interpolator, built on first use: the controller's path only asks for single poses."""
        return Slerp(self.t, Rotation.from_quat(self._quaternion))

    def pose(self, time: float) -> Pose:
        """The pose at one ``time`` (the control loop's query: numpy on the two neighbouring samples, the
        same interpolation as :meth:`positions` and :meth:`quaternions` without scipy's per-call cost)."""
        return Pose(*self.state_at(time))

    def state_at(self, time: float) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`pose` as (position, quaternion) arrays, the quaternion as interpolated (not renormalised)."""
        times = self._times
        time = min(max(float(time), 0.0), times[-1])
        if len(times) == 1:
            return self.position[0], self._q0
        k = min(max(bisect_right(times, time) - 1, 0), len(times) - 2)
        fraction = (time - times[k]) / (times[k + 1] - times[k])
        if fraction in (0.0, 1.0):   # on a sample: the sample itself, to the bit
            k += int(fraction)
            return self.position[k], self._quaternion[k]
        position = self.position[k] + fraction * (self.position[k + 1] - self.position[k])
        return position, slerp_rotation(self._quaternion[k], self._segment_rotation(k), fraction)

    def _segment_rotation(self, k: int) -> np.ndarray:
        """Rotation vector from sample ``k`` to ``k + 1`` in sample ``k``'s frame (cached: the control loop
        interpolates within one segment many times)."""
        rotation = self._rotations.get(k)
        if rotation is None:
            q0, q1 = self._quaternion[k], self._quaternion[k + 1]
            rotation = self._rotations[k] = rotation_vector(quaternion_multiply(quaternion_conjugate(q0), q1))
        return rotation

    def gripper_at(self, time: float) -> float:
        return float(np.interp(time, self.t, self.gripper))


def _plan_times(duration: float, period: float) -> np.ndarray:
    n = max(1, int(np.ceil(duration / period - 1e-9)))
    return np.linspace(0.0, duration, n + 1) if duration > 0 else np.zeros(1)


def _solve_joints(path: CartesianPath, times: np.ndarray, kin: ArmKinematics, q_now: np.ndarray,
                  limits: SafetyLimits) -> tuple[np.ndarray, float, float]:
    positions, quaternions = path.positions(times), path.quaternions(times)
    q = np.empty((len(times), kin.description.dof))
    seed, worst_pos, worst_ang = np.asarray(q_now, dtype=float), 0.0, 0.0
    angle_tol = np.radians(limits.ik_angle_tol_deg)
    for k in range(len(times)):
        seed, pos_err, ang_err = kin.ik(Pose(positions[k], quaternions[k]), seed)
        if pos_err > limits.ik_position_tol or ang_err > angle_tol:
            where = ", ".join(f"{v:.3f}" for v in positions[k])
            raise MotionRefused(
                f"refused: unreachable pose at t={times[k]:.2f} s (TCP [{where}] m): within the joint limits "
                f"the arm gets no closer than {pos_err * 1000:.1f} mm / {np.degrees(ang_err):.1f} deg",
                "the path leaves the arm's reach", float(times[k]),
                f"TCP [{where}] m: within the joint limits no closer than {pos_err * 1000:.1f} mm / "
                f"{np.degrees(ang_err):.1f} deg")
        q[k] = seed
        worst_pos, worst_ang = max(worst_pos, pos_err), max(worst_ang, ang_err)
    return q, worst_pos, worst_ang


def _check_joint_speed(times: np.ndarray, q: np.ndarray, q_now: np.ndarray, kin: ArmKinematics,
                       limits: SafetyLimits) -> None:
    allowed = limits.joint_speed_fraction * kin.joints.max_velocity
    full_q = np.vstack([q_now, q])
    full_t = np.concatenate([[-limits.plan_period], times])
    speed = np.abs(np.diff(full_q, axis=0)) / np.diff(full_t)[:, None]
    ratio = speed / allowed
    if np.max(ratio) > 1.0:
        k, j = np.unravel_index(int(np.argmax(ratio)), ratio.shape)
        when = max(full_t[k + 1], 0.0)
        raise MotionRefused(
            f"refused: too fast for the joints: {kin.description.arm_joints[j]} would turn at {speed[k, j]:.2f} "
            f"rad/s at "
            f"t={when:.2f} s (limit {allowed[j]:.2f} rad/s)",
            f"the path turns {kin.description.arm_joints[j]} too fast", float(when),
            f"{speed[k, j]:.2f} rad/s, limit {allowed[j]:.2f} rad/s")


def plan_motion(trajectory: Trajectory, kin: ArmKinematics, q_now: np.ndarray, tcp_now: Pose,
                limits: SafetyLimits | None = None) -> JointPlan:
    """Check ``trajectory`` (times relative to its first sample) and return its joint plan, or refuse."""
    limits = limits or SafetyLimits()
    check_cartesian(trajectory, tcp_now, limits)
    trajectory = trajectory.with_time_offset(0.0)
    path = CartesianPath(trajectory)
    times = _plan_times(trajectory.duration, limits.plan_period)
    q, pos_err, ang_err = _solve_joints(path, times, kin, q_now, limits)
    _check_joint_speed(times, q, q_now, kin, limits)
    return JointPlan(times, q, trajectory, (pos_err, ang_err))
