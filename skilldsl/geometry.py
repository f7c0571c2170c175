"""Poses and the quaternion helpers every other module uses.

Quaternions are xyzw (scipy order) everywhere. This module owns the conversions: the log map from a unit
quaternion to a rotation vector relative to a reference orientation, its inverse, hemisphere continuity and
pose composition. Rotations are delegated to :class:`scipy.spatial.transform.Rotation`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.spatial.transform import Rotation

IDENTITY_QUATERNION = np.array([0.0, 0.0, 0.0, 1.0])


def normalize_quaternions(q: np.ndarray) -> np.ndarray:
    """Return ``q`` (shape (..., 4)) scaled to unit norm."""
    q = np.asarray(q, dtype=float)
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def enforce_hemisphere(q: np.ndarray, reference: np.ndarray | None = None) -> np.ndarray:
    """Flip signs so that consecutive quaternions have a positive dot product (q_t . q_t+1 > 0).

    With ``reference`` the first quaternion is also put in the hemisphere of ``reference``.
    """
    q = np.array(q, dtype=float, copy=True)
    if reference is not None and np.dot(q[0], reference) < 0:
        q[0] = -q[0]
    dots = np.einsum("ij,ij->i", q[1:], q[:-1])
    # A flip of one sample flips every later one relative to the original sequence.
    signs = np.concatenate([[1.0], np.cumprod(np.where(dots < 0, -1.0, 1.0))])
    return q * signs[:, None]


def quaternion_log(q: np.ndarray, reference: np.ndarray | None = None) -> np.ndarray:
    """Rotation vectors [rad] of ``q`` (N, 4) relative to ``reference``: r = log(ref^-1 * q).

    The relative rotation is taken in the hemisphere of the identity so that the result is the shortest
    rotation (norm <= pi).
    """
    q = np.atleast_2d(q)
    rel = Rotation.from_quat(q)
    if reference is not None:
        rel = Rotation.from_quat(reference).inv() * rel
    return rel.as_rotvec()


def quaternion_exp(r: np.ndarray, reference: np.ndarray | None = None) -> np.ndarray:
    """Inverse of :func:`quaternion_log`: unit quaternions ref * exp(r) for rotation vectors ``r`` (N, 3)."""
    rot = Rotation.from_rotvec(np.atleast_2d(r))
    if reference is not None:
        rot = Rotation.from_quat(reference) * rot
    return enforce_hemisphere(rot.as_quat())


def angle_between_deg(q1: np.ndarray, q2: np.ndarray) -> np.ndarray:
    """Geodesic angle [deg] between quaternions (broadcasting over leading axes).

    Computed as the magnitude of the relative rotation, which stays accurate for tiny angles (an arccos
    of the dot product loses half the digits there).
    """
    a, b = np.broadcast_arrays(np.asarray(q1, dtype=float), np.asarray(q2, dtype=float))
    shape = a.shape[:-1]
    relative = Rotation.from_quat(a.reshape(-1, 4)).inv() * Rotation.from_quat(b.reshape(-1, 4))
    return np.degrees(relative.magnitude()).reshape(shape)


@dataclass(frozen=True)
class Pose:
    """A rigid pose: ``position`` (3,) in metres and unit ``quaternion`` (4,) in xyzw order."""

    position: np.ndarray
    quaternion: np.ndarray = field(default_factory=IDENTITY_QUATERNION.copy)

    def __post_init__(self) -> None:
        position = np.asarray(self.position, dtype=float).reshape(3)
        quaternion = np.asarray(self.quaternion, dtype=float).reshape(4)
        norm = np.linalg.norm(quaternion)
        if not np.isfinite(norm) or norm < 1e-9:
            raise ValueError("Pose quaternion must be a finite, non-zero 4-vector (x, y, z, w)")
        object.__setattr__(self, "position", position)
        object.__setattr__(self, "quaternion", quaternion / norm)

    @classmethod
    def from_rotation(cls, position, rotation: Rotation) -> Pose:
        return cls(position, rotation.as_quat())

    @classmethod
    def from_matrix(cls, matrix: np.ndarray) -> Pose:
        """Pose from a 4x4 homogeneous transform."""
        matrix = np.asarray(matrix, dtype=float)
        return cls(matrix[:3, 3], Rotation.from_matrix(matrix[:3, :3]).as_quat())

    @property
    def rotation(self) -> Rotation:
        return Rotation.from_quat(self.quaternion)

    def as_matrix(self) -> np.ndarray:
        """4x4 homogeneous transform."""
        matrix = np.eye(4)
        matrix[:3, :3] = self.rotation.as_matrix()
        matrix[:3, 3] = self.position
        return matrix

    def compose(self, other: Pose) -> Pose:
        """``self * other``: ``other`` expressed in this pose's frame, returned in the parent frame."""
        return Pose(self.position + self.rotation.apply(other.position), (self.rotation * other.rotation).as_quat())

    def __mul__(self, other: Pose) -> Pose:
        return self.compose(other)

    def inverse(self) -> Pose:
        inv = self.rotation.inv()
        return Pose(-inv.apply(self.position), inv.as_quat())

    def translated(self, offset, frame: str = "local") -> Pose:
        """Pose moved by ``offset`` [m] along this pose's own axes (``frame="local"``) or the world axes."""
        offset = np.asarray(offset, dtype=float).reshape(3)
        if frame == "local":
            offset = self.rotation.apply(offset)
        elif frame != "world":
            raise ValueError(f"frame must be 'local' or 'world', not {frame!r}")
        return Pose(self.position + offset, self.quaternion)

    def rotated(self, axis, angle_rad: float, frame: str = "local") -> Pose:
        """Pose rotated by ``angle_rad`` about ``axis``, an axis of its own frame (``local``) or of the world."""
        axis = np.asarray(axis, dtype=float).reshape(3)
        delta = Rotation.from_rotvec(axis / np.linalg.norm(axis) * angle_rad)
        rotation = self.rotation * delta if frame == "local" else delta * self.rotation
        return Pose(self.position, rotation.as_quat())

    def distance_to(self, other: Pose) -> tuple[float, float]:
        """(position distance [m], geodesic angle [deg]) to ``other``."""
        return (
            float(np.linalg.norm(self.position - other.position)),
            float(angle_between_deg(self.quaternion, other.quaternion)),
        )

    def as_vector(self, reference: np.ndarray | None = None) -> np.ndarray:
        """6-vector [x, y, z, rx, ry, rz] with the rotation vector relative to ``reference``."""
        return np.concatenate([self.position, quaternion_log(self.quaternion, reference)[0]])

    @classmethod
    def from_vector(cls, vector, reference: np.ndarray | None = None) -> Pose:
        vector = np.asarray(vector, dtype=float).reshape(6)
        return cls(vector[:3], quaternion_exp(vector[3:], reference)[0])

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Pose):
            return NotImplemented
        return bool(np.array_equal(self.position, other.position) and np.array_equal(self.quaternion, other.quaternion))

    def __hash__(self) -> int:
        return hash((self.position.tobytes(), self.quaternion.tobytes()))

    def __repr__(self) -> str:
        p = ", ".join(f"{v:.4f}" for v in self.position)
        q = ", ".join(f"{v:.4f}" for v in self.quaternion)
        return f"Pose(position=({p}), quaternion=({q}))"
