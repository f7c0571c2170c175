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

import numbers

import numpy as np

from skilldsl.demos import DEFAULT_DT, Trajectory
from skilldsl.encoders import _gaussian
from skilldsl.encoders.base import Encoder, Rollout, register_encoder
from skilldsl.errors import UserError
from skilldsl.files.limits import MAX_COMPONENTS, MAX_ITERATIONS

TEMPORAL_SCALE_RANGE = (0.5, 2.0)


@register_encoder
class GMREncoder(Encoder):
    """Gaussian mixture model over [phase, 6-D pose] with Gaussian mixture regression.

    Hyperparameters (defaults from Table I of the comparative study):
    ``n_components`` K, an int or ``"auto"`` (elbow of the log-likelihood over K = 1..``max_components``,
    see :func:`skilldsl.encoders._gaussian.elbow_index`); ``reg_covar`` added to the covariance diagonal in
    z-scored units; ``max_iter`` and ``tol`` of EM; ``n_init`` EM restarts; ``seed`` for the EM
    initialisation; ``init`` EM's starting point, ``"phase"`` (one component per equal phase slice, the
    default) or ``"kmeans"`` (see :func:`skilldsl.encoders._gaussian.fit_gmm`); ``dt`` [s] and
    ``smoothing_s`` [s] of the shared preprocessing.

    Learned: ``weights_`` (K,), ``means_`` (K, 7), ``covariances_`` (K, 7, 7) over [phase, pose] in SI units
    (rotation vectors relative to ``reference_quaternion_``), ``n_components_`` and, for ``"auto"``,
    ``log_likelihood_curve_`` (total log-likelihood for K = 1..max; empty otherwise).
    """

    name = "gmr"
    generate_params = frozenset({"temporal_scale"})
    _learned = ("weights_", "means_", "covariances_", "n_components_", "log_likelihood_curve_", "rest_phase_")
    _parameter_bounds = {**Encoder._parameter_bounds, "n_components": (1, MAX_COMPONENTS),
                         "max_components": (1, MAX_COMPONENTS), "max_iter": (1, MAX_ITERATIONS), "n_init": (1, 100)}

    def __init__(self, n_components: int | str = 3, max_components: int = 8, reg_covar: float = 1e-6,
                 max_iter: int = 300, tol: float = 1e-4, n_init: int = 1, seed: int = 0, init: str = "phase",
                 dt: float = DEFAULT_DT, smoothing_s: float = 0.0):
        super().__init__(dt=dt, smoothing_s=smoothing_s)
        self.n_components = n_components
        self.max_components = max_components
        self.reg_covar = reg_covar
        self.max_iter = max_iter
        self.tol = tol
        self.n_init = n_init
        self.seed = seed
        self.init = init

    def check_hyperparameters(self) -> None:
        mixture_settings(self)

    # --- fitting ------------------------------------------------------------------------------------------
    def _fit(self, states: list[np.ndarray], demos: list[Trajectory]) -> None:
        data = np.vstack([np.column_stack([d.phase(), x]) for d, x in zip(demos, states, strict=True)])
        weights, means, covariances, curve = fit_mixture(self, data)
        self.weights_, self.means_, self.covariances_ = weights, means, covariances
        self.n_components_ = len(weights)
        self.log_likelihood_curve_ = curve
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


# --- helpers shared with tpgmm -------------------------------------------------------------------------------
def fit_mixture(encoder, data: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Validate the mixture hyperparameters of ``encoder`` and fit ``data`` (N, D) with them.

    Returns weights, means, covariances (original units) and the log-likelihood curve (empty unless
    ``n_components="auto"``).
    """
    kwargs, k = mixture_settings(encoder)
    curve = np.empty(0)
    if k is None:
        k, curve = _gaussian.select_n_components(data, encoder.max_components, **kwargs)
    if k > len(data):
        raise UserError(f"encoder {encoder.name!r}: n_components={k} exceeds the {len(data)} training samples")
    weights, means, covariances, _ = _gaussian.fit_gmm(data, k, **kwargs)
    return weights, means, covariances, curve


def mixture_settings(encoder) -> tuple[dict, int | None]:
    """The validated EM settings of ``encoder`` and its number of components (None for ``"auto"``);
    UserError naming the first hyperparameter out of range. Needs no data: ``skilldsl check`` calls it."""
    kwargs = dict(reg_covar=_check_number(encoder, "reg_covar", minimum=0.0),
                  max_iter=_check_int(encoder, "max_iter", 1), tol=_check_number(encoder, "tol", minimum=0.0),
                  seed=_check_int(encoder, "seed", 0), n_init=_check_int(encoder, "n_init", 1),
                  init=_check_choice(encoder, "init", ("phase", "kmeans")))
    if isinstance(encoder.n_components, str):
        if encoder.n_components != "auto":
            raise UserError(f"encoder {encoder.name!r}: n_components must be a positive integer or 'auto', "
                            f"got {encoder.n_components!r}")
        _check_int(encoder, "max_components", 1)
        return kwargs, None
    return kwargs, _check_int(encoder, "n_components", 1)


def time_grid(base_duration: float, dt: float, temporal_scale: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """Times [s] and phases of a uniform grid over T_out = ``temporal_scale`` * ``base_duration``.

    The grid is t_i = i dt and ends exactly at T_out (the last step may be shorter); phase = t / T_out.
    ``temporal_scale`` outside [0.5, 2] is a :class:`UserError`.
    """
    low, high = TEMPORAL_SCALE_RANGE
    if (not isinstance(temporal_scale, numbers.Real) or isinstance(temporal_scale, bool)
            or not low <= temporal_scale <= high):
        raise UserError(f"temporal_scale must be a number in [{low}, {high}], got {temporal_scale!r}")
    total = float(temporal_scale) * float(base_duration)
    t = np.arange(0.0, total, dt)
    if t.size == 0 or total - t[-1] > 1e-9:
        t = np.append(t, total)
    else:
        t[-1] = total
    return t, t / total


def minimum_jerk(phase: np.ndarray) -> np.ndarray:
    """Smooth ramp from 0 to 1: w(s) = 10 s^3 - 15 s^4 + 6 s^5 (zero slope and curvature at both ends)."""
    s = np.clip(phase, 0.0, 1.0)
    return s ** 3 * (10.0 + s * (-15.0 + 6.0 * s))


def blend_offsets(phase: np.ndarray, start_offset: np.ndarray, goal_offset: np.ndarray,
                  rest: float = 1.0) -> np.ndarray:
    """(M, 6) offsets (1 - w) start_offset + w goal_offset with the minimum-jerk ramp w of phase / ``rest``
    (complete from phase ``rest`` on)."""
    w = minimum_jerk(np.asarray(phase) / rest)[:, None]
    return (1.0 - w) * start_offset[None, :] + w * goal_offset[None, :]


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


def _check_int(encoder, name: str, minimum: int) -> int:
    value = getattr(encoder, name)
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < minimum:
        raise UserError(f"encoder {encoder.name!r}: {name} must be an integer >= {minimum}, got {value!r}")
    return int(value)


def _check_number(encoder, name: str, minimum: float) -> float:
    value = getattr(encoder, name)
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not np.isfinite(value) or value < minimum:
        raise UserError(f"encoder {encoder.name!r}: {name} must be a finite number >= {minimum}, got {value!r}")
    return float(value)


def _check_choice(encoder, name: str, choices: tuple[str, ...]) -> str:
    value = getattr(encoder, name)
    if value not in choices:
        raise UserError(f"encoder {encoder.name!r}: {name} must be one of {', '.join(map(repr, choices))}, "
                        f"got {value!r}")
    return value
