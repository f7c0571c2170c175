"""Preprocessing steps shared by every encoder, each a function, composed by :func:`preprocess`.

resample (linear position, SLERP orientation, uniform grid) -> normalise quaternions -> hemisphere
continuity -> optional smoothing. :func:`to_state` / :func:`from_state` map between a Trajectory and the
6-D Euclidean state [x, y, z, rx, ry, rz] (rotation vectors relative to a reference orientation) the
encoders work in.
"""

from __future__ import annotations

import numpy as np

from skilldsl.demos.trajectory import Trajectory
from skilldsl.files.limits import DEFAULT_DT
from skilldsl.geometry import enforce_hemisphere, normalize_quaternions, quaternion_exp, quaternion_log


def resample(trajectory: Trajectory, dt: float = DEFAULT_DT) -> Trajectory:
    """Resample onto a uniform grid from the first sample with step ``dt`` [s].

    Position and gripper are interpolated linearly, orientation by SLERP. The grid ends at the last sample
    (the final step may be shorter than ``dt`` so that the demonstrated goal is kept exactly).
    """
    if dt <= 0:
        raise ValueError(f"dt must be positive, got {dt}")
    t0, t1 = trajectory.t[0], trajectory.t[-1]
    grid = t0 + np.arange(0.0, t1 - t0, dt)
    if grid.size == 0 or t1 - grid[-1] > 1e-9:
        grid = np.append(grid, t1)
    if grid.shape == trajectory.t.shape and np.allclose(grid, trajectory.t, rtol=0.0, atol=1e-9):
        return trajectory  # already on the grid (recorded at the target rate): nothing to interpolate
    position = np.column_stack([np.interp(grid, trajectory.t, trajectory.position[:, k]) for k in range(3)])
    gripper = np.interp(grid, trajectory.t, trajectory.gripper)
    from scipy.spatial.transform import Rotation, Slerp

    quaternion = Slerp(trajectory.t, Rotation.from_quat(trajectory.quaternion))(grid).as_quat()
    return Trajectory(grid, position, quaternion, gripper)


def normalize(trajectory: Trajectory) -> Trajectory:
    """Unit-norm quaternions (compensates drift from sensors and interpolation)."""
    quaternion = normalize_quaternions(trajectory.quaternion)
    return Trajectory(trajectory.t, trajectory.position, quaternion, trajectory.gripper)


def hemisphere_continuity(trajectory: Trajectory, reference: np.ndarray | None = None) -> Trajectory:
    """Flip quaternion signs so that q_t . q_t+1 > 0 (no spurious pi jumps)."""
    q = enforce_hemisphere(trajectory.quaternion, reference)
    return Trajectory(trajectory.t, trajectory.position, q, trajectory.gripper)


def smooth(trajectory: Trajectory, sigma_s: float) -> Trajectory:
    """Gaussian smoothing of position and orientation with standard deviation ``sigma_s`` [s].

    End points are kept so that start and goal are not pulled inwards.
    """
    from scipy.ndimage import gaussian_filter1d

    if sigma_s <= 0:
        return trajectory
    dt = float(np.median(np.diff(trajectory.t)))
    sigma = sigma_s / dt
    reference = trajectory.quaternion[0]
    rotvec = quaternion_log(trajectory.quaternion, reference)
    position = gaussian_filter1d(trajectory.position, sigma, axis=0, mode="nearest")
    rotvec = gaussian_filter1d(rotvec, sigma, axis=0, mode="nearest")
    position[[0, -1]] = trajectory.position[[0, -1]]
    quaternion = quaternion_exp(rotvec, reference)
    quaternion[[0, -1]] = trajectory.quaternion[[0, -1]]
    return hemisphere_continuity(Trajectory(trajectory.t, position, quaternion, trajectory.gripper))


def preprocess(trajectory: Trajectory, dt: float = DEFAULT_DT, smoothing_s: float = 0.0) -> Trajectory:
    """The shared pipeline: resample, normalise, hemisphere continuity, optional smoothing; time from 0."""
    out = resample(normalize(trajectory.with_time_offset(0.0)), dt)
    out = hemisphere_continuity(normalize(out))
    return smooth(out, smoothing_s)


def to_state(trajectory: Trajectory, reference: np.ndarray) -> np.ndarray:
    """(N, 6) state [x, y, z, rx, ry, rz], rotation vectors relative to ``reference`` (log map)."""
    return np.hstack([trajectory.position, quaternion_log(trajectory.quaternion, reference)])


def from_state(t: np.ndarray, state: np.ndarray, gripper: np.ndarray, reference: np.ndarray,
               variance: np.ndarray | None = None) -> Trajectory:
    """Inverse of :func:`to_state`: exp map of the rotation vectors back to unit quaternions."""
    state = np.asarray(state, dtype=float)
    return Trajectory(t, state[:, :3], quaternion_exp(state[:, 3:], reference), gripper, variance)


def mean_quaternion(quaternions: np.ndarray) -> np.ndarray:
    """Average orientation of unit quaternions (N, 4) (the chordal L2 mean, sign-invariant)."""
    from scipy.spatial.transform import Rotation

    return Rotation.from_quat(np.atleast_2d(quaternions)).mean().as_quat()
