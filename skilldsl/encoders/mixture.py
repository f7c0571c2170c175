"""The base of the mixture encoders (``gmr``, ``tpgmm``): their shared EM settings, fitting and timing.

Both fit one Gaussian mixture by EM (:mod:`skilldsl.encoders._gaussian`) with the settings
:data:`skilldsl.encoders.params.MIXTURE` declares, and both sample their output on the uniform grid of
:func:`time_grid`, stretched by the per-call ``temporal_scale``; the minimum-jerk :func:`blend_offsets`
moves the regressed motion onto the requested start and goal.
"""

from __future__ import annotations

import numpy as np

from skilldsl.demos import DEFAULT_DT
from skilldsl.encoders import _gaussian
from skilldsl.encoders.base import Encoder
from skilldsl.encoders.params import TEMPORAL_SCALE
from skilldsl.errors import UserError
from skilldsl.hyperparameters import check


class MixtureEncoder(Encoder):
    """An encoder fitted as one Gaussian mixture: ``n_components`` K (an int or ``"auto"``, the elbow of the
    log-likelihood over K = 1..``max_components``), ``reg_covar`` (added to the covariance diagonal in
    z-scored units), ``max_iter`` and ``tol`` of EM, ``n_init`` restarts, ``seed``, and ``init`` (``"phase"``
    slices or ``"kmeans"``, see :func:`skilldsl.encoders._gaussian.fit_gmm`); ``dt`` and ``smoothing_s`` of
    the shared preprocessing."""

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

    def _fit_mixture(self, data: np.ndarray) -> None:
        """Fit ``data`` (N, D): ``weights_``, ``means_``, ``covariances_`` (original units), ``n_components_``
        and ``log_likelihood_curve_`` (empty unless ``n_components="auto"``)."""
        settings = dict(reg_covar=float(self.reg_covar), max_iter=int(self.max_iter), tol=float(self.tol),
                        seed=int(self.seed), n_init=int(self.n_init), init=self.init)
        curve = np.empty(0)
        if isinstance(self.n_components, str):  # "auto"
            k, curve = _gaussian.select_n_components(data, int(self.max_components), **settings)
        else:
            k = int(self.n_components)
        if k > len(data):
            raise UserError(f"encoder {self.name!r}: n_components={k} exceeds the {len(data)} training samples")
        self.weights_, self.means_, self.covariances_, _ = _gaussian.fit_gmm(data, k, **settings)
        self.n_components_ = len(self.weights_)
        self.log_likelihood_curve_ = curve


def time_grid(base_duration: float, dt: float, temporal_scale: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """Times [s] and phases of a uniform grid over T_out = ``temporal_scale`` * ``base_duration``.

    The grid is t_i = i dt and ends exactly at T_out (the last step may be shorter); phase = t / T_out.
    ``temporal_scale`` outside [0.5, 2] is a :class:`UserError`.
    """
    check("", TEMPORAL_SCALE, temporal_scale)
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
