"""Poses and the quaternion helpers every other module uses; the Archimedean spiral of a planar search.

Quaternions are xyzw (scipy order) everywhere. This module owns the conversions: the log map from a unit
quaternion to a rotation vector relative to a reference orientation, its inverse, hemisphere continuity and
pose composition. Rotations are delegated to :class:`scipy.spatial.transform.Rotation`, except for the few
operations on single poses that run in the simulator's control loop (product, rotation of a vector, relative
angle): scipy's per-call overhead (~25 us) made them a third of an episode's run time, so they are plain numpy.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass, field
from itertools import islice, takewhile
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from scipy.spatial.transform import Rotation

IDENTITY_QUATERNION = np.array([0.0, 0.0, 0.0, 1.0])


def vector_norm(v: np.ndarray) -> float:
    """Euclidean norm of one 1-D float array: what ``np.linalg.norm(v)`` computes (the square root of
    ``v.dot(v)``, to the last bit) without its argument handling, which the control loop paid ~25,000 times an
    episode."""
    return math.sqrt(v.dot(v))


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
    from scipy.spatial.transform import Rotation

    q = np.atleast_2d(q)
    rel = Rotation.from_quat(q)
    if reference is not None:
        rel = Rotation.from_quat(reference).inv() * rel
    return rel.as_rotvec()


def quaternion_exp(r: np.ndarray, reference: np.ndarray | None = None) -> np.ndarray:
    """Inverse of :func:`quaternion_log`: unit quaternions ref * exp(r) for rotation vectors ``r`` (N, 3)."""
    from scipy.spatial.transform import Rotation

    rot = Rotation.from_rotvec(np.atleast_2d(r))
    if reference is not None:
        rot = Rotation.from_quat(reference) * rot
    return enforce_hemisphere(rot.as_quat())


def quaternion_multiply(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product ``a * b`` of xyzw quaternions (broadcasting over leading axes)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.ndim == 1 and b.ndim == 1:             # the control loop's case: Python floats beat array ops
        return np.array(product_of_quaternions(a.tolist(), b.tolist()))
    ax, ay, az, aw = a[..., 0], a[..., 1], a[..., 2], a[..., 3]
    bx, by, bz, bw = b[..., 0], b[..., 1], b[..., 2], b[..., 3]
    return np.stack([aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz], axis=-1)


def quaternion_conjugate(q: np.ndarray) -> np.ndarray:
    """Conjugate (the inverse of a unit quaternion) of xyzw quaternions."""
    return np.asarray(q, dtype=float) * np.array([-1.0, -1.0, -1.0, 1.0])


def quaternion_rotate(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Vector ``v`` (3,) rotated by the unit xyzw quaternion ``q`` (4,): v + w t + u x t with t = 2 u x v."""
    return np.array(rotated_vector(np.asarray(q, dtype=float).tolist(), np.asarray(v, dtype=float).tolist()))


# -- the control loop's pose arithmetic on plain floats (a 3- or 4-sequence of Python floats each) ------------
def product_of_quaternions(a, b) -> tuple[float, float, float, float]:
    """The Hamilton product ``a * b`` of two xyzw quaternions given as float sequences."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz)


def rotated_vector(q, v) -> tuple[float, float, float]:
    """``v`` rotated by the unit quaternion ``q`` (float sequences): v + w t + u x t with t = 2 u x v."""
    x, y, z, w = q
    vx, vy, vz = v
    tx, ty, tz = 2.0 * (y * vz - z * vy), 2.0 * (z * vx - x * vz), 2.0 * (x * vy - y * vx)
    return (vx + w * tx + y * tz - z * ty, vy + w * ty + z * tx - x * tz, vz + w * tz + x * ty - y * tx)


def pose_distance(position_a, quaternion_a, position_b, quaternion_b) -> tuple[float, float]:
    """:meth:`Pose.distance_to` on float sequences: (position distance [m], geodesic angle [deg])."""
    distance = math.sqrt(sum((a - b) ** 2 for a, b in zip(position_a, position_b, strict=True)))
    return distance, quaternion_angle_deg(quaternion_a, quaternion_b)


def quaternion_angle_deg(a, b) -> float:
    """:func:`angle_between_deg` of two quaternions given as float sequences (normalised first), to the bit:
    numpy's arctan2, which is not always libm's."""
    norm_a, norm_b = math.sqrt(sum(c * c for c in a)), math.sqrt(sum(c * c for c in b))
    ax, ay, az, aw = (c / norm_a for c in a)
    x, y, z, w = product_of_quaternions((-ax, -ay, -az, aw), [c / norm_b for c in b])
    return math.degrees(2.0 * float(np.arctan2(math.sqrt(x * x + y * y + z * z), abs(w))))


def rotation_vector(q: np.ndarray) -> np.ndarray:
    """Rotation vector [rad] of one unit xyzw quaternion (the shortest rotation, norm <= pi)."""
    q = np.asarray(q, dtype=float)
    if q[3] < 0:
        q = -q
    norm = vector_norm(q[:3])
    if norm < 1e-12:
        return 2.0 * q[:3]
    return 2.0 * np.arctan2(norm, q[3]) * q[:3] / norm


def slerp(q0: np.ndarray, q1: np.ndarray, fraction: float) -> np.ndarray:
    """The unit quaternion ``fraction`` of the way from ``q0`` to ``q1`` along the shortest rotation (one
    pair; what :class:`scipy.spatial.transform.Slerp` does between two neighbouring key rotations)."""
    return slerp_rotation(q0, rotation_vector(quaternion_multiply(quaternion_conjugate(q0), q1)), fraction)


def slerp_rotation(q0: np.ndarray, rotation: np.ndarray, fraction: float) -> np.ndarray:
    """``q0`` turned by ``fraction`` of ``rotation`` (a rotation vector in ``q0``'s frame): :func:`slerp` with
    the relative rotation of the pair computed once (a path interpolates many times between two samples)."""
    vector = rotation * fraction
    angle = vector_norm(vector)
    step = np.array([0.0, 0.0, 0.0, 1.0]) if angle < 1e-12 else np.array(
        [*(vector / angle * np.sin(angle / 2.0)).tolist(), np.cos(angle / 2.0)])
    return quaternion_multiply(q0, step)


def angle_between_deg(q1: np.ndarray, q2: np.ndarray) -> np.ndarray:
    """Geodesic angle [deg] between quaternions (broadcasting over leading axes).

    Computed from the relative rotation as 2 atan2(|xyz|, |w|), which stays accurate for tiny angles (an
    arccos of the dot product loses half the digits there).
    """
    q1, q2 = np.asarray(q1, dtype=float), np.asarray(q2, dtype=float)
    if q1.ndim == 1 and q2.ndim == 1:
        return np.float64(quaternion_angle_deg(q1.tolist(), q2.tolist()))
    q1 = q1 / np.linalg.norm(q1, axis=-1, keepdims=True)
    q2 = q2 / np.linalg.norm(q2, axis=-1, keepdims=True)
    relative = quaternion_multiply(quaternion_conjugate(q1), q2)
    return np.degrees(2.0 * np.arctan2(np.linalg.norm(relative[..., :3], axis=-1), np.abs(relative[..., 3])))


@dataclass(frozen=True)
class Pose:
    """A rigid pose: ``position`` (3,) in metres and unit ``quaternion`` (4,) in xyzw order."""

    position: np.ndarray
    quaternion: np.ndarray = field(default_factory=IDENTITY_QUATERNION.copy)

    def __post_init__(self) -> None:
        position = np.asarray(self.position, dtype=float).reshape(3)
        quaternion = np.asarray(self.quaternion, dtype=float).reshape(4)
        norm = vector_norm(quaternion)
        if not math.isfinite(norm) or norm < 1e-9:
            raise ValueError("Pose quaternion must be a finite, non-zero 4-vector (x, y, z, w)")
        object.__setattr__(self, "position", position)
        object.__setattr__(self, "quaternion", quaternion / norm)

    @classmethod
    def from_rotation(cls, position, rotation: Rotation) -> Pose:
        return cls(position, rotation.as_quat())

    @classmethod
    def from_matrix(cls, matrix: np.ndarray) -> Pose:
        """Pose from a 4x4 homogeneous transform."""
        from scipy.spatial.transform import Rotation

        matrix = np.asarray(matrix, dtype=float)
        return cls(matrix[:3, 3], Rotation.from_matrix(matrix[:3, :3]).as_quat())

    @property
    def rotation(self) -> Rotation:
        from scipy.spatial.transform import Rotation

        return Rotation.from_quat(self.quaternion)

    def as_matrix(self) -> np.ndarray:
        """4x4 homogeneous transform."""
        matrix = np.eye(4)
        matrix[:3, :3] = self.rotation.as_matrix()
        matrix[:3, 3] = self.position
        return matrix

    def compose(self, other: Pose) -> Pose:
        """``self * other``: ``other`` expressed in this pose's frame, returned in the parent frame."""
        return Pose(self.position + quaternion_rotate(self.quaternion, other.position),
                    quaternion_multiply(self.quaternion, other.quaternion))

    def __mul__(self, other: Pose) -> Pose:
        return self.compose(other)

    def inverse(self) -> Pose:
        inverse = quaternion_conjugate(self.quaternion)
        return Pose(-quaternion_rotate(inverse, self.position), inverse)

    def translated(self, offset, frame: str = "local") -> Pose:
        """Pose moved by ``offset`` [m] along this pose's own axes (``frame="local"``) or the world axes."""
        offset = np.asarray(offset, dtype=float).reshape(3)
        if frame == "local":
            offset = quaternion_rotate(self.quaternion, offset)
        elif frame != "world":
            raise ValueError(f"frame must be 'local' or 'world', not {frame!r}")
        return Pose(self.position + offset, self.quaternion)

    def rotated(self, axis, angle_rad: float, frame: str = "local") -> Pose:
        """Pose rotated by ``angle_rad`` about ``axis``, an axis of its own frame (``local``) or of the world."""
        from scipy.spatial.transform import Rotation

        axis = np.asarray(axis, dtype=float).reshape(3)
        delta = Rotation.from_rotvec(axis / np.linalg.norm(axis) * angle_rad)
        rotation = self.rotation * delta if frame == "local" else delta * self.rotation
        return Pose(self.position, rotation.as_quat())

    def distance_to(self, other: Pose) -> tuple[float, float]:
        """(position distance [m], geodesic angle [deg]) to ``other``."""
        return pose_distance(self.position.tolist(), self.quaternion.tolist(), other.position.tolist(),
                             other.quaternion.tolist())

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


def _spiral(pitch: float, step: float) -> Iterator[tuple[float, np.ndarray]]:
    """(radius, point) along the Archimedean spiral r = pitch * phi / (2 pi), one arc length ``step`` apart to first
    order (the chords come out up to 4% longer near the centre)."""
    phi, b = 0.0, pitch / (2 * np.pi)
    yield 0.0, np.zeros(2)
    while True:
        r = b * phi
        phi += step / max(np.hypot(r, b), 1e-9)
        r = b * phi
        yield r, r * np.array([np.cos(phi), np.sin(phi)])


def spiral_points(pitch: float, step: float, radius: float) -> np.ndarray:
    """(K, 2) points of the Archimedean spiral r = pitch * phi / (2 pi) [m], about ``step`` apart along it, out to
    ``radius``; the first is the centre. A blind search that visits them misses no disk of radius about
    max(pitch, step) / 2 inside ``radius``."""
    return np.array([point for _, point in takewhile(lambda rp: rp[0] <= radius, _spiral(pitch, step))])


def spiral_point(index: int, pitch: float, step: float) -> np.ndarray:
    """Point ``index`` (0: the centre) of :func:`spiral_points` (2,) [m], whatever the radius."""
    if index < 0 or pitch <= 0 or step <= 0:
        raise ValueError(f"spiral point {index} of pitch {pitch:g} and step {step:g}: needs index >= 0, "
                         "pitch > 0, step > 0")
    return next(islice(_spiral(pitch, step), int(index), None))[1]
