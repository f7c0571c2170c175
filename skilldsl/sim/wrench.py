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
        self._weights = arm.link_masses(self._links)[:, None] * np.array([0.0, 0.0, -arm.world.config.gravity])
        self._weight = self._weights.sum(axis=0)

    def tool_load(self) -> tuple[np.ndarray, np.ndarray]:
        """Weight of the tool [N] and its torque about the flange origin [N m], base frame."""
        return self._load(self.arm.link_coms(self._links), self.arm.flange_pose().position)

    def _load(self, coms: np.ndarray, origin: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return self._weight, _cross(coms - origin, self._weights).sum(axis=0)

    def read_noiseless(self) -> np.ndarray:
        """Compensated external wrench [N, N m] without noise."""
        flange = self.arm.flange_pose()
        reaction = self.arm.flange_reaction()
        # the flange's rotation applied to the reaction by quaternion (scipy's Rotation costs more per call than
        # the arithmetic of the two vectors; the sensor is read every control step by the contact tasks)
        support = quaternion_rotate(flange.quaternion, reaction[:3])
        coms = self.arm.link_coms(self._links)
        support_torque = quaternion_rotate(flange.quaternion, reaction[3:]) + _cross(coms[0] - flange.position, support)
        weight, weight_torque = self._load(coms, flange.position)
        force = -support - weight
        torque = -support_torque - weight_torque
        point = self.arm.description.torque_point
        if point is not None:      # the robot file's torque point instead of the flange origin
            torque = torque + _cross(flange.position - (flange * self.arm.tcp_offset * point).position, force)
        return np.concatenate([force, torque])

    def read(self) -> np.ndarray:
        """Compensated external wrench [Fx, Fy, Fz, Tx, Ty, Tz] with the sensor noise."""
        noise = np.concatenate([self.rng.normal(0.0, self.force_noise, 3),
                                self.rng.normal(0.0, self.torque_noise, 3)])
        return self.read_noiseless() + noise


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``np.cross`` of 3-vectors (broadcasting over leading axes) with the same products and differences,
    without its axis handling, which costs more than the arithmetic on the sensor's few vectors."""
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=-1)
