"""The xArm's own limits, checked on a motion's joint plan before anything is sent.

The shared checks (:mod:`skilldsl.robot.safety`) and the plan's reachability and joint speeds
(:func:`skilldsl.sim.safety.plan_motion`) come first; then :class:`ControllerLimits` holds what the SDK and
the controller would refuse or fault on mid-motion: the SDK's joint ranges of the connected arm
(``XCONF.Robot.JOINT_LIMITS``, for its axis count and type), the servo joint speed the SDK clamps to (pi
rad/s) and its TCP speed cap (1000 mm/s), and, when the controller is in reduced mode, its reduced joint
ranges, joint and TCP speeds and TCP boundary (as set in UFACTORY Studio: the cell's fence).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from skilldsl.robot.base import MotionRefused
from skilldsl.sim.safety import JointPlan
from skilldsl.xarm.sdk import sdk_joint_ranges

#: the SDK's servo joint speed clamp [rad/s] and TCP speed cap [m/s]
SDK_MAX_JOINT_SPEED, SDK_MAX_TCP_SPEED = np.pi, 1.0


@dataclass(frozen=True)
class ControllerLimits:
    """Joint ranges [rad] (n, 2), joint speed [rad/s], TCP speed [m/s] and TCP box [m] (or None)."""

    joint_ranges: np.ndarray
    max_joint_speed: float = SDK_MAX_JOINT_SPEED
    max_tcp_speed: float = SDK_MAX_TCP_SPEED
    tcp_box: tuple[np.ndarray, np.ndarray] | None = None
    source: str = "the SDK's limits"

    @classmethod
    def of_arm(cls, api, dof: int, fallback_ranges) -> ControllerLimits:
        """The limits of the arm behind ``api`` (an SDK connection): the SDK's table for its type, narrowed by
        the reduced mode when the controller has it on; ``fallback_ranges`` when the SDK has no table."""
        ranges = sdk_joint_ranges(getattr(api, "axis", dof), getattr(api, "device_type", 0)) or fallback_ranges
        ranges = np.asarray(ranges, dtype=float)[:dof]
        limits = cls(ranges)
        if getattr(api, "is_reduced_mode", 0):
            limits = limits.reduced(api, dof)
        return limits

    def reduced(self, api, dof: int) -> ControllerLimits:
        """These limits narrowed by the controller's reduced-mode settings (radians: the SDK connection is)."""
        ranges = self.joint_ranges.copy()
        reduced = np.asarray(getattr(api, "reduced_joint_limits", []) or [], dtype=float)[:dof]
        if len(reduced) == dof:
            ranges[:, 0] = np.maximum(ranges[:, 0], reduced[:, 0])
            ranges[:, 1] = np.minimum(ranges[:, 1], reduced[:, 1])
        joint_speed = float(getattr(api, "reduced_max_joint_speed", 0) or 0) or self.max_joint_speed
        tcp_speed = float(getattr(api, "reduced_max_tcp_speed", 0) or 0) / 1000.0 or self.max_tcp_speed
        box = getattr(api, "reduced_tcp_boundary", None)     # [x max, x min, y max, y min, z max, z min] mm
        tcp_box = None
        if box and len(box) == 6 and abs(box[0]) < 9999:
            tcp_box = (np.array(box[1::2], dtype=float) / 1000.0, np.array(box[0::2], dtype=float) / 1000.0)
        return ControllerLimits(ranges, min(joint_speed, self.max_joint_speed), min(tcp_speed, self.max_tcp_speed),
                                tcp_box, "the controller's reduced mode")

    def check(self, plan: JointPlan, joint_names) -> None:
        """Refuse ``plan`` if the controller would: joints out of range, too fast, TCP too fast or outside."""
        low, high = self.joint_ranges[:, 0], self.joint_ranges[:, 1]
        outside = (plan.q < low) | (plan.q > high)
        if outside.any():
            k, j = np.argwhere(outside)[0]
            raise MotionRefused(
                f"refused by {self.source}: {joint_names[j]} would reach {np.degrees(plan.q[k, j]):.1f} deg at "
                f"t={plan.t[k]:.2f} s (range {np.degrees(low[j]):.1f} .. {np.degrees(high[j]):.1f} deg)")
        if len(plan.t) > 1:
            speeds = np.abs(np.diff(plan.q, axis=0)) / np.diff(plan.t)[:, None]
            if speeds.max() > self.max_joint_speed:
                k, j = np.unravel_index(int(np.argmax(speeds)), speeds.shape)
                raise MotionRefused(f"refused by {self.source}: {joint_names[j]} would turn at {speeds[k, j]:.2f} "
                                    f"rad/s at t={plan.t[k]:.2f} s (limit {self.max_joint_speed:.2f} rad/s)")
        trajectory = plan.trajectory
        if len(trajectory) > 1:
            linear = np.linalg.norm(np.diff(trajectory.position, axis=0), axis=1) / np.diff(trajectory.t)
            if linear.max() > self.max_tcp_speed:
                k = int(np.argmax(linear))
                raise MotionRefused(f"refused by {self.source}: TCP speed {linear[k]:.2f} m/s at "
                                    f"t={trajectory.t[k]:.2f} s (limit {self.max_tcp_speed:.2f} m/s)")
        if self.tcp_box is not None:
            box_low, box_high = self.tcp_box
            out = np.any((trajectory.position < box_low) | (trajectory.position > box_high), axis=1)
            if out.any():
                k = int(np.argmax(out))
                where = ", ".join(f"{v:.3f}" for v in trajectory.position[k])
                raise MotionRefused(f"refused by {self.source}: the TCP would leave the controller's boundary at "
                                    f"t={trajectory.t[k]:.2f} s ([{where}] m)")
