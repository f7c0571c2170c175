"""The Trajectory type: time-stamped TCP poses plus gripper opening."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from skilldsl.geometry import Pose, normalize_quaternions


@dataclass(frozen=True)
class Trajectory:
    """A TCP trajectory.

    ``t`` (N,) seconds, ``position`` (N, 3) metres, ``quaternion`` (N, 4) unit xyzw, ``gripper`` (N,) opening
    in [0, 1] (1 = open). ``variance`` optionally carries a per-sample (N, 6) pose variance (GMR).
    """

    t: np.ndarray
    position: np.ndarray
    quaternion: np.ndarray
    gripper: np.ndarray
    variance: np.ndarray | None = None

    def __post_init__(self) -> None:
        t = np.asarray(self.t, dtype=float).reshape(-1)
        n = t.shape[0]
        position = np.asarray(self.position, dtype=float).reshape(n, 3)
        quaternion = normalize_quaternions(np.asarray(self.quaternion, dtype=float).reshape(n, 4))
        gripper = np.asarray(self.gripper, dtype=float).reshape(n)
        object.__setattr__(self, "t", t)
        object.__setattr__(self, "position", position)
        object.__setattr__(self, "quaternion", quaternion)
        object.__setattr__(self, "gripper", gripper)
        if self.variance is not None:
            object.__setattr__(self, "variance", np.asarray(self.variance, dtype=float).reshape(n, -1))

    def __len__(self) -> int:
        return self.t.shape[0]

    @property
    def duration(self) -> float:
        return float(self.t[-1] - self.t[0])

    @property
    def start(self) -> Pose:
        return self.pose(0)

    @property
    def goal(self) -> Pose:
        return self.pose(-1)

    def pose(self, index: int) -> Pose:
        return Pose(self.position[index], self.quaternion[index])

    def poses(self) -> list[Pose]:
        return [self.pose(i) for i in range(len(self))]

    def phase(self) -> np.ndarray:
        """Normalised phase in [0, 1] (eq. 8 of the comparative study)."""
        span = self.t[-1] - self.t[0]
        return (self.t - self.t[0]) / span if span > 0 else np.zeros_like(self.t)

    def with_time_offset(self, t0: float = 0.0) -> Trajectory:
        """The same trajectory with time starting at ``t0``."""
        return Trajectory(self.t - self.t[0] + t0, self.position, self.quaternion, self.gripper, self.variance)
