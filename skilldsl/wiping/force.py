"""Contact-force control along the table normal, and in-plane compliance, from the wrist F/T sensor.

The arm is position-controlled; the wiper's pad is compliant (:mod:`skilldsl.wiping.tool`), so the contact
force grows with how far the pad is pressed into the table. :class:`ContactForceController` is an
admittance law on the normal offset ``d`` of the commanded pad below the planned path::

    d_dot = -(k_i e + k_p e_dot),   e = f_set - f_n

(proportional-integral on the force error ``e`` [N]; ``f_n`` is the measured force along the normal with
the tare removed), limited in speed and depth. With a pad stiffness K [N/m], the loop gain per step is
k_i K dt, kept well below 1 (the defaults give about 0.3 at 3 kN/m and 50 Hz).

:class:`InPlaneCompliance` lets a person push the tool aside: the in-plane force beyond a deadband
(friction and pushed parts stay below it) moves an in-plane offset at ``1 / damping`` [m/s per N], like a
hand-guided compliant arm. The offset stays where the person left it, so the tool is then off its track and
the behaviour tree has to bring it back (skill 1).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class ContactForceController:
    """PI admittance on the normal force; see the module docstring. Forces [N], offsets [m], rates [m/s]."""

    setpoint: float = 10.0
    k_i: float = 0.008          # m / (N s)
    k_p: float = 0.0             # m / N
    max_speed: float = 0.05     # m/s of the normal offset
    max_depth: float = 0.02     # m below the plan
    max_lift: float = 0.02      # m above the plan
    offset: float = 0.0
    _previous_error: float | None = field(default=None, repr=False)

    def __post_init__(self) -> None:
        if not self.setpoint > 0:
            raise ValueError(f"the contact force setpoint must be positive, got {self.setpoint} N")

    def update(self, normal_force: float, dt: float) -> float:
        """New offset [m] (positive = pressed deeper) after measuring ``normal_force`` [N] over ``dt`` [s]."""
        error = self.setpoint - float(normal_force)
        change = self.k_i * error * dt
        if self._previous_error is not None:
            change += self.k_p * (error - self._previous_error)
        self._previous_error = error
        limit = self.max_speed * dt
        self.offset = float(np.clip(self.offset + np.clip(change, -limit, limit), -self.max_lift, self.max_depth))
        return self.offset


@dataclass
class InPlaneCompliance:
    """In-plane offset [m] that yields to forces beyond ``deadband`` [N] at ``1/damping`` [m/(s N)]."""

    deadband: float = 15.0
    damping: float = 400.0      # N s / m
    max_speed: float = 0.15     # m/s
    offset: np.ndarray = field(default_factory=lambda: np.zeros(3))

    def yields(self, force: np.ndarray, normal: np.ndarray) -> bool:
        """Whether ``force`` (3,) [N] is beyond the deadband in the plane of ``normal``: someone is pushing."""
        return float(np.linalg.norm(_planar(force, normal))) > self.deadband

    def update(self, force: np.ndarray, normal: np.ndarray, dt: float) -> np.ndarray:
        """New offset (3,) after the external force ``force`` (3,) [N]; ``normal`` is the table normal."""
        planar = _planar(force, normal)
        size = float(np.linalg.norm(planar))
        if size > self.deadband:
            speed = min((size - self.deadband) / self.damping, self.max_speed)
            self.offset = self.offset + planar / size * speed * dt
        return self.offset


def _planar(force: np.ndarray, normal: np.ndarray) -> np.ndarray:
    normal = np.asarray(normal, dtype=float)
    force = np.asarray(force, dtype=float)
    return force - np.dot(force, normal) * normal


class Tare:
    """Sensor bias [N] (e.g. the wiper's own weight) averaged over readings taken out of contact."""

    def __init__(self) -> None:
        self._sum, self._n = np.zeros(3), 0

    def add(self, force: np.ndarray) -> None:
        self._sum += np.asarray(force, dtype=float)[:3]
        self._n += 1

    @property
    def count(self) -> int:
        return self._n

    @property
    def bias(self) -> np.ndarray:
        return self._sum / max(self._n, 1)
