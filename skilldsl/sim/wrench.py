"""The wrist force/torque sensor: PyBullet's joint F/T sensing on the flange joint, compensated and noisy.

PyBullet reports the reaction wrench of the robot file's fixed F/T joint (the xArm6: link6 -> gripper base):
the force and torque the arm applies to the tool, in the flange frame, the torque taken about the gripper
base's centre of mass (measured: that is the point that makes the static balance close); it is moved to the
flange origin (the TCP link's) here. At rest with nothing touching, that reaction only carries the tool's
weight. The sensor returns the *external* wrench on the tool (what the environment and any held object
apply), in the robot base frame, about the flange origin, or about the robot file's ``torque_point``:

    F_ext = -R F_reaction - sum_i m_i g
    T_ext = -(R T_reaction + (b - o) x R F_reaction) - sum_i (c_i - o) x m_i g

with R the flange orientation, o its origin, b the gripper base's centre of mass, m_i and c_i the masses
and current centres of mass of the tool links (gripper base and fingers; the fingers move, so the centres
are read each time from the robot's own model). Pressing the tool down on the table reads Fz > 0 (the table
pushes up); a held 0.2 kg object reads Fz = -1.96 N. Gaussian noise of ``force_noise`` [N] and
``torque_noise`` [N m] per axis is added. Inertial forces of an accelerating tool are not compensated (as on
a real sensor without a model of motion).
"""

from __future__ import annotations

import numpy as np

from skilldsl.geometry import quaternion_rotate
from skilldsl.sim.arm import Arm


class WrenchSensor:
    """External tool wrench from the flange joint's reaction (see the module docstring)."""

    def __init__(self, arm: Arm, force_noise: float = 0.0, torque_noise: float = 0.0,
                 rng: np.random.Generator | None = None) -> None:
        if force_noise < 0 or torque_noise < 0:
            raise ValueError("noise standard deviations must be >= 0")
        self.arm = arm
        self.force_noise, self.torque_noise = float(force_noise), float(torque_noise)
        self.rng = rng or np.random.default_rng(0)
        self._links = arm.tool_links()          # the flange link first
        # The arm's links keep their masses: the tool's weight is a constant.
        weights = arm.link_masses(self._links)[:, None] * np.array([0.0, 0.0, -arm.world.config.gravity])
        self._weight = weights.sum(axis=0)
        self._weight_rows, self._weight_list = weights.tolist(), self._weight.tolist()

    def tool_load(self) -> tuple[np.ndarray, np.ndarray]:
        """Weight of the tool [N] and its torque about the flange origin [N m], base frame."""
        flange, coms = self.arm.flange_pose_and_coms(self._links)
        return self._weight, np.array(self._weight_torque(coms, flange.position.tolist()))

    def _weight_torque(self, coms: list[tuple[float, float, float]], origin: list[float]) -> list[float]:
        """sum_i (c_i - o) x m_i g: the rows added in order, as ``np.sum(axis=0)`` adds them."""
        total = None
        for com, weight in zip(coms, self._weight_rows, strict=True):
            lever = [c - o for c, o in zip(com, origin, strict=True)]
            torque = _cross(lever, weight)
            total = torque if total is None else [t + u for t, u in zip(total, torque, strict=True)]
        return total

    def read_noiseless(self) -> np.ndarray:
        """Compensated external wrench [N, N m] without noise."""
        # Plain floats on the few 3-vectors (each operation the one numpy would do on them, so the reading is
        # the same to the bit): the sensor is read every control step by the contact tasks, and numpy's
        # per-call overhead was most of its cost.
        flange, coms = self.arm.flange_pose_and_coms(self._links)
        origin = flange.position.tolist()
        reaction = self.arm.flange_reaction()
        support, force = self._support_and_force(flange.quaternion, reaction)
        lever = [c - o for c, o in zip(coms[0], origin, strict=True)]
        support_torque = [r + t for r, t in zip(quaternion_rotate(flange.quaternion, reaction[3:]).tolist(),
                                                 _cross(lever, support), strict=True)]
        weight_torque = self._weight_torque(coms, origin)
        torque = [-s - w for s, w in zip(support_torque, weight_torque, strict=True)]
        point = self.arm.description.torque_point
        if point is not None:      # the robot file's torque point instead of the flange origin
            offset = (flange.position - (flange * self.arm.tcp_offset * point).position).tolist()
            torque = [t + c for t, c in zip(torque, _cross(offset, force), strict=True)]
        return np.array(force + torque)

    def read(self) -> np.ndarray:
        """Compensated external wrench [Fx, Fy, Fz, Tx, Ty, Tz] with the sensor noise."""
        return self.read_noiseless() + self._noise()

    def read_force(self) -> np.ndarray:
        """``read()[:3]`` to the bit, the noise stream included (the torque noise is drawn and dropped), without
        the torques: one flange query instead of every tool link's (the contact percept reads the force every
        control step)."""
        _, force = self._support_and_force(self.arm.flange_pose().quaternion, self.arm.flange_reaction())
        return np.array(force) + self._noise()[:3]

    def _support_and_force(self, flange_quaternion: np.ndarray, reaction: np.ndarray) -> tuple[list, list]:
        """(the force the arm applies to the tool, the external force on it) [N], base frame: R F_reaction and
        -R F_reaction - the tool's weight."""
        support = quaternion_rotate(flange_quaternion, reaction[:3]).tolist()
        return support, [-s - w for s, w in zip(support, self._weight_list, strict=True)]

    def _noise(self) -> np.ndarray:
        return np.concatenate([self.rng.normal(0.0, self.force_noise, 3), self.rng.normal(0.0, self.torque_noise, 3)])


def _cross(a: list[float], b: list[float]) -> list[float]:
    """The cross product of two 3-vectors, with ``np.cross``'s products and differences."""
    a0, a1, a2 = a
    b0, b1, b2 = b
    return [a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0]
