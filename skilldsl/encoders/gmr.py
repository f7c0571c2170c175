"""GMM-GMR: a Gaussian mixture over [phase, pose] and Gaussian mixture regression on the phase.

Section II-E of the comparative study (../shared/papers/001): every preprocessed demonstration is augmented
with its normalised phase T = (t - t0) / (t_end - t0) (eq. 8), the stacked samples Z = [T | x y z rx ry rz]
are modelled by a K-component full-covariance GMM fitted by EM on z-scored columns (eq. 9), and a
trajectory is retrieved in closed form as the conditional mean E[pose | T] with its covariance, for every
query phase at once.

Timing: the output lasts T_out = gamma * T_base, with T_base the ``duration`` argument or the mean
demonstrated duration and gamma the per-call ``temporal_scale`` in [0.5, 2]; the uniform grid t_i = i dt
(plus T_out itself) maps to the phase T_i = t_i / T_out.

Generalisation: the regression alone always returns the demonstrated endpoints mu(0), mu(1). For a new
start s and goal g the offsets are blended over the phase,
offset(T) = (1 - w(T)) (s - mu(0)) + w(T) (g - mu(1)) with the minimum-jerk ramp w(u) = 10u^3 - 15u^4 + 6u^5
of u = min(T / T_rest, 1), so the trajectory begins exactly at s, ends exactly at g, and keeps the
demonstrated shape in between (w has zero velocity and acceleration at both ends, so no jerk is added
there). T_rest (``rest_phase_``) is the phase from which the demonstrations' mean pose stays within 5 mm /
2 deg of its end: the goal offset is complete when the demonstrations come to rest. Without it a grasp
that descends and then holds still (PICK) would still be sliding sideways by the unblended remainder of
the offset -- 4 cm for a goal 30 cm from the demonstrated ones -- while its fingers reach the object.

>>> from skilldsl.encoders import make_encoder
>>> enc = make_encoder("gmr", n_components=3)            # doctest: +SKIP
>>> traj = enc.fit(demos).generate(start, goal, temporal_scale=1.5)   # doctest: +SKIP
>>> traj.variance.shape                                  # doctest: +SKIP
(N, 6)
"""

from __future__ import annotations

import numpy as np

from skilldsl.demos import Trajectory
from skilldsl.encoders import _gaussian
from skilldsl.encoders.base import Rollout, register_encoder
from skilldsl.encoders.mixture import MixtureEncoder, blend_offsets, time_grid


@register_encoder
class GMREncoder(MixtureEncoder):
    """Gaussian mixture model over [phase, 6-D pose] with Gaussian mixture regression.

    Hyperparameters (defaults from Table I of the comparative study): those of
    :class:`~skilldsl.encoders.mixture.MixtureEncoder` (``n_components``, ``max_components``, ``reg_covar``,
    ``max_iter``, ``tol``, ``n_init``, ``seed``, ``init``, ``dt``, ``smoothing_s``).

    Learned: ``weights_`` (K,), ``means_`` (K, 7), ``covariances_`` (K, 7, 7) over [phase, pose] in SI units
    (rotation vectors relative to ``reference_quaternion_``), ``n_components_`` and, for ``"auto"``,
    ``log_likelihood_curve_`` (total log-likelihood for K = 1..max; empty otherwise).
    """

    name = "gmr"
    _learned = ("weights_", "means_", "covariances_", "n_components_", "log_likelihood_curve_", "rest_phase_")

    # --- fitting ------------------------------------------------------------------------------------------
    def _fit(self, states: list[np.ndarray], demos: list[Trajectory]) -> None:
        self._fit_mixture(np.vstack([np.column_stack([d.phase(), x]) for d, x in zip(demos, states, strict=True)]))
        self.rest_phase_ = rest_phase(states, demos)

    # --- regression ---------------------------------------------------------------------------------------
    def regress(self, phase) -> tuple[np.ndarray, np.ndarray]:
        """Conditional mean (M, 6) and covariance (M, 6, 6) of the pose at phases ``phase`` (M,), vectorised."""
        self._check_fitted()
        phase = np.asarray(phase, dtype=float).reshape(-1, 1)
        return _gaussian.condition(self.weights_, self.means_, self.covariances_, phase)

    # --- generation ---------------------------------------------------------------------------------------
    def _generate(self, start: np.ndarray, goal: np.ndarray, duration: float | None, dt: float,
                  temporal_scale: float = 1.0) -> Rollout:
        t, phase = time_grid(self.mean_duration_ if duration is None else duration, dt, temporal_scale)
        mean, cov = self.regress(phase)
        state = mean + blend_offsets(phase, start - mean[0], goal - mean[-1], self.rest_phase_)
        return Rollout(t, state, phase, np.diagonal(cov, axis1=1, axis2=2).copy())


#: a demonstration is at rest once its mean pose stays this close to its end [m, rad]
REST_TOLERANCE = (0.005, np.radians(2.0))
#: the blend of the start and goal offsets takes at least this much of the phase
MIN_REST_PHASE = 0.5


def rest_phase(states: list[np.ndarray], demos: list[Trajectory], samples: int = 201) -> float:
    """The phase from which the demonstrations' mean state (position, rotation vector) stays within
    :data:`REST_TOLERANCE` of its final value, at least :data:`MIN_REST_PHASE`."""
    grid = np.linspace(0.0, 1.0, samples)
    mean = np.mean([np.column_stack([np.interp(grid, d.phase(), x[:, k]) for k in range(x.shape[1])])
                    for d, x in zip(demos, states, strict=True)], axis=0)
    deviation = mean - mean[-1]
    moving = (np.linalg.norm(deviation[:, :3], axis=1) > REST_TOLERANCE[0]) | \
             (np.linalg.norm(deviation[:, 3:], axis=1) > REST_TOLERANCE[1])
    last_moving = np.flatnonzero(moving)
    rest = grid[last_moving[-1] + 1] if last_moving.size and last_moving[-1] + 1 < samples else 1.0
    return float(max(rest, MIN_REST_PHASE))
