"""Task-parameterised GMM (Calinon 2016, "A tutorial on task-parameterized movement learning and retrieval").

Two task frames per demonstration: the start frame (the demonstrated start pose) and the goal frame (the
demonstrated end pose). Each frame j acts on the 6-D state x = [p, r] (position, rotation vector relative
to the encoder's reference orientation) through an affine map x = A_j x^(j) + b_j with

    A_j = blockdiag(R_j, Q_j),   b_j = [o_j, r_j],

o_j and R_j the frame's world position and rotation matrix, r_j its rotation vector and Q_j = exp(r_j) the
rotation matrix of that relative orientation. Every demonstration is seen from both of its frames,
x^(j) = A_j^T (x - b_j), and one EM fits a GMM over [phase, x^(1), x^(2)] (13-D); this joint mixture shares the
responsibilities across frames as in the tutorial (it additionally keeps the cross-frame covariances, which
reproduction does not use). At reproduction the new start and goal poses give new frames; for each frame a
GMR on the phase gives N(mu^(j)(s), S^(j)(s)) in frame coordinates, mapped to the world as
N(A_j mu^(j) + b_j, A_j S^(j) A_j^T), and the product of the two Gaussians at each phase is the output
(the frame that saw less variation at that phase wins: the start frame early, the goal frame late).

Orientation approximation: the position part is exact. For the rotation-vector part the frame map treats
the relative orientation of a pose with respect to the frame as the rotated difference of rotation vectors,
r^(j) = Q_j^T (r - r_j), the first-order (small relative rotation) linearisation of log(exp(r_j)^-1 exp(r)).
It is consistent to first order under rotations of the whole scene, but its error grows with the angle
between the pose and its frame and with the distance of both from the reference orientation; keep the
demonstrated rotations within a few tens of degrees of their frames.

The product is taken per block: positions with positions, rotations with rotations. Each frame's GMR keeps
its position-rotation covariance, but the product does not: with it, a goal tilted by a fraction of a degree
(what perception gets wrong; the demonstrations never tilted) made the frames disagree in rotation, and the
product settled the disagreement through those cross terms by moving the path: the shipped PICK's path moved
1-2 cm for a goal tilted 0.2 deg and 6-11 cm for 1 deg, out of the arm's reach from a high start. Per block,
a tilt moves it by what the tilt moves the goal frame's own positions (2-5 mm for 1 deg; docs/encoders.md).

With ``exact_endpoints`` (default) the small residual between the product and the requested start and goal
is removed with the minimum-jerk offset blend of the ``gmr`` encoder, so the trajectory starts exactly at the
start pose and ends exactly at the goal pose.
"""

from __future__ import annotations

import numpy as np

from skilldsl.demos import DEFAULT_DT, Trajectory
from skilldsl.encoders import _gaussian
from skilldsl.encoders.base import Rollout, register_encoder
from skilldsl.encoders.mixture import MixtureEncoder, blend_offsets, time_grid

N_FRAMES = 2
STATE_DIM = 6
#: added to each frame's world covariance before the product [m^2 or rad^2]: keeps it invertible
COVARIANCE_JITTER = 1e-12


def frame_transform(pose_state: np.ndarray, reference_quaternion: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Affine map (A (6, 6), b (6,)) of the task frame at the 6-D pose ``pose_state`` (see module docs)."""
    from scipy.spatial.transform import Rotation

    relative = Rotation.from_rotvec(pose_state[3:])
    world = Rotation.from_quat(reference_quaternion) * relative
    a = np.zeros((STATE_DIM, STATE_DIM))
    a[:3, :3] = world.as_matrix()
    a[3:, 3:] = relative.as_matrix()
    return a, np.array(pose_state, dtype=float)


def to_frame(states: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """States (N, 6) expressed in the frame (A, b): A^T (x - b) (A is orthogonal)."""
    return (states - b) @ a


@register_encoder
class TPGMMEncoder(MixtureEncoder):
    """Task-parameterised GMM with a start frame and a goal frame; product of Gaussians at reproduction.

    Hyperparameters as the ``gmr`` encoder (``n_components`` int or ``"auto"``, ``max_components``,
    ``reg_covar``, ``max_iter``, ``tol``, ``n_init``, ``seed``, ``init``, ``dt``, ``smoothing_s``) plus
    ``exact_endpoints``. Learned: ``weights_`` (K,), ``means_`` (K, 13), ``covariances_`` (K, 13, 13) over
    [phase, x in start frame, x in goal frame], ``n_components_``, ``log_likelihood_curve_``.
    """

    name = "tpgmm"
    _learned = ("weights_", "means_", "covariances_", "n_components_", "log_likelihood_curve_")

    def __init__(self, n_components: int | str = 3, max_components: int = 8, reg_covar: float = 1e-6,
                 max_iter: int = 300, tol: float = 1e-4, n_init: int = 1, seed: int = 0, init: str = "phase",
                 exact_endpoints: bool = True, dt: float = DEFAULT_DT, smoothing_s: float = 0.0):
        super().__init__(n_components=n_components, max_components=max_components, reg_covar=reg_covar,
                         max_iter=max_iter, tol=tol, n_init=n_init, seed=seed, init=init, dt=dt,
                         smoothing_s=smoothing_s)
        self.exact_endpoints = exact_endpoints

    def _fit(self, states: list[np.ndarray], demos: list[Trajectory]) -> None:
        rows = []
        for demo, x in zip(demos, states, strict=True):
            frames = [frame_transform(pose, self.reference_quaternion_) for pose in (x[0], x[-1])]
            rows.append(np.column_stack([demo.phase()] + [to_frame(x, a, b) for a, b in frames]))
        self._fit_mixture(np.vstack(rows))

    def frame_gaussians(self, phase, frames: list[tuple[np.ndarray, np.ndarray]]) -> tuple[np.ndarray, np.ndarray]:
        """Per-frame GMR at ``phase`` (M,) mapped to the world by ``frames`` [(A, b), ...]:
        means (F, M, 6) and covariances (F, M, 6, 6)."""
        phase = np.asarray(phase, dtype=float).reshape(-1, 1)
        means, covs = [], []
        for j, (a, b) in enumerate(frames):
            dims = [0, *range(1 + STATE_DIM * j, 1 + STATE_DIM * (j + 1))]
            mu, cov = _gaussian.marginal(self.means_, self.covariances_, dims)
            local_mean, local_cov = _gaussian.condition(self.weights_, mu, cov, phase)
            means.append(local_mean @ a.T + b)
            covs.append(a @ local_cov @ a.T + COVARIANCE_JITTER * np.eye(STATE_DIM))
        return np.stack(means), _gaussian.symmetrize(np.stack(covs))

    def regress(self, phase, start: np.ndarray, goal: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Mean (M, 6) and covariance (M, 6, 6) of the product of the frame Gaussians at ``phase`` (M,) for
        the frames of the 6-D poses ``start`` and ``goal``, position and rotation blocks apart (the
        covariance's cross blocks are 0)."""
        self._check_fitted()
        frames = [frame_transform(np.asarray(p, dtype=float), self.reference_quaternion_) for p in (start, goal)]
        means, covs = self.frame_gaussians(phase, frames)
        mean, cov = np.zeros(means.shape[1:]), np.zeros(covs.shape[1:])
        for block in (slice(0, 3), slice(3, STATE_DIM)):       # per block: see the module docstring
            mean[:, block], cov[:, block, block] = _gaussian.gaussian_product(means[..., block],
                                                                              covs[..., block, block])
        return mean, cov

    def _generate(self, start: np.ndarray, goal: np.ndarray, duration: float | None, dt: float,
                  temporal_scale: float = 1.0) -> Rollout:
        t, phase = time_grid(self.mean_duration_ if duration is None else duration, dt, temporal_scale)
        mean, cov = self.regress(phase, start, goal)
        if self.exact_endpoints:
            mean = mean + blend_offsets(phase, start - mean[0], goal - mean[-1])
        return Rollout(t, mean, phase, np.diagonal(cov, axis1=1, axis2=2).copy())
