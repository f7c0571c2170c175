"""The ``dmp`` encoder: a discrete dynamic movement primitive per state dimension (Ijspeert et al. 2013).

>>> enc = make_encoder("dmp").fit(demos)                       # doctest: +SKIP
>>> traj = enc.generate(start, goal, duration=3.0, dt=0.02)    # doctest: +SKIP

The 6-D state is [x, y, z, rx, ry, rz] (rotation vectors relative to ``reference_quaternion_``). One DMP is
fitted per demonstration by locally weighted regression, with tau equal to that demonstration's duration;
the weights, starts and goals are averaged over demonstrations (the comparative study, eq. 7). The forcing
term has no (g - x0) amplitude factor (see :mod:`skilldsl.encoders._dmp_core`): a dimension whose start
equals its goal is handled like any other, and the learned shape is reproduced unchanged, in absolute
units, for a new start and goal; the attractor alone moves the motion to the new goal.

Generation integrates from the requested start at rest, with tau = ``duration`` (default:
``temporal_scaling`` x the mean demonstrated duration), for at least tau and then on until the motion has
converged (|x - g| < ``convergence_tol`` and |v| = |tau x'| < ``convergence_tol`` in every dimension) or
``max_duration_factor`` x tau has passed (default 1.1: a requested duration is kept to within 10 %). The
attractor settles at the end of the demonstrated motion within a fraction of a millimetre by tau; what it
would still gain by waiting (tenths of a millimetre on noisy demonstrations, whose forcing term never quite
vanishes) is not worth the robot standing still for up to several tau.
"""

from __future__ import annotations

import math

import numpy as np

from skilldsl.demos import DEFAULT_DT, Trajectory
from skilldsl.encoders import _dmp_core as core
from skilldsl.encoders.base import Encoder, Rollout, register_encoder

#: first rollout horizon tried, in units of tau (then max_duration_factor)
_FIRST_HORIZON = 1.6


@register_encoder
class DMP(Encoder):
    """Discrete DMP over the 6-D pose state.

    Parameters (defaults: the comparative study, Table I)
    ----------
    n_basis : number N of Gaussian basis functions per dimension.
    alpha_z : spring-damper gain alpha_z of the transformation system.
    beta_z : stiffness ratio beta_z; ``None`` means alpha_z / 4 (critical damping).
    alpha_s : decay rate alpha_s of the canonical system (phase s = exp(-alpha_s t / tau)).
    temporal_scaling : tau at generation = temporal_scaling x mean demonstrated duration, when no duration
        is given.
    basis_overlap : value in (0, 1) of a basis function at its neighbour's centre (sets the widths).
    convergence_tol : |x - g| and |v| below which the rollout counts as converged [m, rad].
    max_duration_factor : rollouts stop at this many tau even when not converged.
    dt, smoothing_s : shared preprocessing (resampling step [s], Gaussian smoothing [s]).
    """

    name = "dmp"
    #: models fitted before the uniform fitting grid (revision 2) are retrained
    fit_revision = 2
    _learned = ("weights_", "start_", "goal_")

    def __init__(self, n_basis: int = 100, alpha_z: float = 25.0, beta_z: float | None = None,
                 alpha_s: float = 1.0, temporal_scaling: float = 1.0, basis_overlap: float = 0.5,
                 convergence_tol: float = 1e-4, max_duration_factor: float = 1.1, dt: float = DEFAULT_DT,
                 smoothing_s: float = 0.0):
        super().__init__(dt=dt, smoothing_s=smoothing_s)
        self.n_basis = n_basis
        self.alpha_z = alpha_z
        self.beta_z = beta_z
        self.alpha_s = alpha_s
        self.temporal_scaling = temporal_scaling
        self.basis_overlap = basis_overlap
        self.convergence_tol = convergence_tol
        self.max_duration_factor = max_duration_factor

    # --- hyperparameters ----------------------------------------------------------------------------------
    @property
    def _beta_z(self) -> float:
        """The stiffness ratio in use (alpha_z / 4 unless given)."""
        return self.alpha_z / 4.0 if self.beta_z is None else float(self.beta_z)

    def _basis(self) -> tuple[np.ndarray, np.ndarray]:
        return core.basis_functions(self.n_basis, self.alpha_s, self.basis_overlap)

    # --- fitting ------------------------------------------------------------------------------------------
    def _fit(self, states: list[np.ndarray], demos: list[Trajectory]) -> None:
        self.weights_ = self._fit_each(states, demos).mean(axis=0)
        self.start_ = np.mean([x[0] for x in states], axis=0)
        self.goal_ = np.mean([x[-1] for x in states], axis=0)

    def _fit_each(self, states: list[np.ndarray], demos: list[Trajectory]) -> np.ndarray:
        """The forcing weights of each demonstration, (K, N, 6), each fitted on a uniform grid
        (:func:`~skilldsl.encoders._dmp_core.uniform_grid`) with tau equal to its duration."""
        centres, widths = self._basis()
        grids = [core.uniform_grid(demo.t, x, self.dt) for demo, x in zip(demos, states, strict=True)]
        # demonstrations on the same time grid are fitted together (one evaluation of the basis functions)
        groups: dict[bytes, list[int]] = {}
        for k, (t, _) in enumerate(grids):
            groups.setdefault(t.tobytes(), []).append(k)
        weights = np.empty((len(states), self.n_basis, states[0].shape[1]))
        for members in groups.values():
            t = grids[members[0]][0]
            batch = np.stack([grids[k][1] for k in members])
            weights[members] = core.fit_weights(t, batch, float(t[-1] - t[0]), self.alpha_z, self._beta_z,
                                                self.alpha_s, centres, widths)
        return weights

    # --- generation ---------------------------------------------------------------------------------------
    def _forcing_weights(self, start: np.ndarray, goal: np.ndarray, **params) -> np.ndarray:
        """The (N, 6) weights used for this start and goal (the plain DMP uses the learned ones as they are)."""
        return self.weights_

    def _generate(self, start: np.ndarray, goal: np.ndarray, duration: float | None, dt: float,
                  **params) -> Rollout:
        tau = float(duration) if duration is not None else self.temporal_scaling * self.mean_duration_
        weights = self._forcing_weights(start, goal, **params)
        return self._rollout(start, goal, weights, tau, dt)

    def _rollout(self, start: np.ndarray, goal: np.ndarray, weights: np.ndarray, tau: float, dt: float) -> Rollout:
        """Integrate at ``dt`` for at least tau, then until converged (at most max_duration_factor x tau).

        The horizon is tried first at ``_FIRST_HORIZON`` x tau, where most rollouts have converged, and only
        if needed at the cap (the forcing term over the horizon is most of the cost).
        """
        n_tau = math.ceil(tau / dt - 1e-9) + 1
        n_cap = max(math.floor(self.max_duration_factor * tau / dt + 1e-9) + 1, n_tau)
        n_first = min(math.ceil(_FIRST_HORIZON * tau / dt) + 1, n_cap)
        centres, widths = self._basis()
        for n_max in dict.fromkeys((n_first, n_cap)):
            t = np.arange(n_max) * dt
            force = core.forcing(core.phase(t + 0.5 * dt, tau, self.alpha_s), weights, centres, widths)
            position, velocity = core.integrate(start, goal, force, tau, self.alpha_z, self._beta_z, dt)
            n = core.converged_length(position, velocity, goal, n_tau, self.convergence_tol)
            if n < n_max:
                break
        return Rollout(t=t[:n], state=position[:n], phase=np.minimum(t[:n] / tau, 1.0))
