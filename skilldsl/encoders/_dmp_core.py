"""The numerical core shared by the ``dmp`` and ``rdmp`` encoders (Ijspeert et al. 2013).

Per dimension, with phase s, goal g, temporal scaling tau [s]::

    tau v' = alpha_z (beta_z (g - x) - v) + f(s),   tau x' = v,   tau s' = -alpha_s s
    f(s)   = s * sum_i psi_i(s) w_i / sum_i psi_i(s),   psi_i(s) = exp(-h_i (s - c_i)^2)

The forcing term carries **no amplitude factor** (g - x0): weights are learned in the units of the state
(m or rad), so a dimension whose demonstrated start equals its goal needs no division and the weights of
several demonstrations can be averaged even when their displacements differ in size or sign. Generalising
the *shape* to a new start/goal is the job of the attractor (``dmp``) or of an explicit geometric transform
of the forcing term (``rdmp``).

Everything is vectorised over dimensions (and over demonstrations that share a time grid): fitting is one
locally weighted regression per basis function, done as two matrix products; integration uses the exact
discretisation of the linear spring-damper (zero-order hold of the forcing term sampled at mid-step) and
runs as IIR filters (``scipy.signal.lfilter``) over all dimensions at once, so a rollout has no Python loop
over time.
"""

from __future__ import annotations

import math

import numpy as np

#: samples at rest prepended to a demonstration before differentiating it
_REST_BEFORE = 2
#: rest appended after the goal, in units of tau
REST_AFTER = 0.25


def phase(t: np.ndarray, tau: float, alpha_s: float) -> np.ndarray:
    """Canonical system solution s(t) = exp(-alpha_s t / tau) (t [s], tau [s])."""
    return np.exp(-alpha_s * np.asarray(t, dtype=float) / tau)


def basis_functions(n_basis: int, alpha_s: float, overlap: float) -> tuple[np.ndarray, np.ndarray]:
    """Centres c_i and widths h_i of ``n_basis`` Gaussians in phase.

    Centres are equally spaced in time over [0, tau] (so exponentially in phase, from s = 1 down to
    s = exp(-alpha_s)); each width is chosen so that a basis function has the value ``overlap`` at the next
    centre: h_i = -ln(overlap) / (c_{i+1} - c_i)^2 (the last one repeats its neighbour's width).
    """
    centres = np.exp(-alpha_s * np.linspace(0.0, 1.0, n_basis))
    if n_basis == 1:
        return centres, np.array([-np.log(overlap) / (1.0 - np.exp(-alpha_s)) ** 2])
    spacing = np.diff(centres)
    widths = -np.log(overlap) / spacing**2
    return centres, np.append(widths, widths[-1])


def _log_activations(s: np.ndarray, centres: np.ndarray, widths: np.ndarray) -> np.ndarray:
    """log psi_i(s), shape (M, N)."""
    logits = s[:, None] - centres
    logits *= logits  # in place: several times faster than ``** 2`` on a new array
    logits *= -widths
    return logits


def _shifted_activations(s: np.ndarray, centres: np.ndarray, widths: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """psi_i(s) / max_j psi_j(s), shape (M, N), and its row sums (M,): the normalised activations are their
    ratio. Shifting by the row maximum (a softmax) keeps them from underflowing to 0/0 far past the last
    centre, where the nearest basis function takes all the weight."""
    logits = _log_activations(s, centres, widths)
    logits -= logits.max(axis=1, keepdims=True)
    psi = np.exp(logits, out=logits)
    return psi, psi.sum(axis=1)


def normalized_activations(s: np.ndarray, centres: np.ndarray, widths: np.ndarray) -> np.ndarray:
    """psi_i(s) / sum_j psi_j(s), shape (M, N)."""
    psi, total = _shifted_activations(s, centres, widths)
    return psi / total[:, None]


def forcing(s: np.ndarray, weights: np.ndarray, centres: np.ndarray, widths: np.ndarray) -> np.ndarray:
    """Forcing term f(s) for every phase sample and dimension, shape (M, D); ``weights`` is (N, D)."""
    psi, total = _shifted_activations(s, centres, widths)
    return (s / total)[:, None] * (psi @ weights)


def forcing_targets(t: np.ndarray, states: np.ndarray, tau: float, alpha_z: float, beta_z: float) -> np.ndarray:
    """f_target = tau^2 x'' - alpha_z (beta_z (g - x) - tau x') of a demonstration ``states`` (M, D).

    Derivatives by finite differences on the (possibly non-uniform) time grid ``t`` (M,) [s]; g is the
    last sample.
    """
    steps = np.diff(t)
    spacing = steps[0] if np.allclose(steps, steps[0], rtol=1e-9, atol=0.0) else t  # a scalar is faster
    velocity = np.gradient(states, spacing, axis=0)
    acceleration = np.gradient(velocity, spacing, axis=0)
    return tau**2 * acceleration - alpha_z * (beta_z * (states[-1] - states) - tau * velocity)


def pad_at_rest(t: np.ndarray, states: np.ndarray, before: int, after: int) -> tuple[np.ndarray, np.ndarray]:
    """A demonstration ``states`` (M, D) extended by ``before`` / ``after`` samples at rest at its start /
    goal, with the grid ``t`` extended at its median step."""
    step = float(np.median(np.diff(t)))
    t_before = t[0] - step * np.arange(before, 0, -1)
    t_after = t[-1] + step * np.arange(1, after + 1)
    padded = np.vstack([np.repeat(states[:1], before, axis=0), states, np.repeat(states[-1:], after, axis=0)])
    return np.concatenate([t_before, t, t_after]), padded


def uniform_grid(t: np.ndarray, states: np.ndarray, step: float) -> tuple[np.ndarray, np.ndarray]:
    """A demonstration ``states`` (M, D) on times ``t`` (M,) moved onto the uniform grid from ``t[0]`` to
    ``t[-1]`` whose step is closest to ``step`` (linear interpolation; unchanged when already on it).

    Resampling at a fixed step leaves a shorter last step when the duration is no multiple of it
    (:func:`skilldsl.demos.resample` keeps the demonstrated goal exactly). Differentiated twice, the recording
    noise over that one short step becomes a large final forcing target, which the last basis function carries
    on past tau: 0.5 mm of noise over a 10 ms step pushed rollouts 1-7 mm off a goal by 1.1 tau. On a uniform
    grid the goal is kept and every step weighs the noise alike.
    """
    count = max(1, round((t[-1] - t[0]) / step))
    grid = np.linspace(t[0], t[-1], count + 1)
    if grid.shape == t.shape and np.allclose(grid, t, rtol=0.0, atol=1e-9):
        return t, states
    return grid, np.column_stack([np.interp(grid, t, column) for column in states.T])


def fit_weights(t: np.ndarray, states: np.ndarray, tau: float, alpha_z: float, beta_z: float, alpha_s: float,
                centres: np.ndarray, widths: np.ndarray) -> np.ndarray:
    """Locally weighted regression of the forcing weights, one set per demonstration.

    ``states`` is one demonstration (M, D) or K demonstrations sharing the time grid ``t`` (K, M, D); the
    result is (N, D) or (K, N, D). The basis activations depend only on the grid, so K demonstrations on one
    grid cost one evaluation of them and one matrix product.

    For every basis i independently: w_i = sum_t a_i s f_target / sum_t a_i s^2 (the closed form of
    Ijspeert et al. 2013, eq. 2.14, with the amplitude factor taken as 1), where the regression weights
    a_i = psi_i / sum_j psi_j are the normalised activations, i.e. the share basis i has in f at each sample.

    The demonstration is taken to start and end at rest, as rollouts do: before differentiating, it is
    padded with a few samples at rest before the start, and with ``REST_AFTER`` x tau at rest after the goal,
    which also enter the regression. The reason: with alpha_s = 1 the phase is still exp(-1) = 0.37 at
    t = tau, and past the last centre the last basis function takes all of f(s) = w_N s. Fitted on the
    demonstration alone, w_N would carry the final deceleration and push the rollout up to a millimetre
    away from the goal after tau; fitted on the rest that follows too, w_N is close to 0 and the rollout
    settles at the goal.
    """
    step = float(np.median(np.diff(t)))
    after = max(math.ceil(REST_AFTER * tau / step), 2)
    n_basis, shape = len(centres), states.shape
    columns = np.moveaxis(states, -2, 0).reshape(shape[-2], -1)  # (M, K * D): demonstrations side by side
    t_pad, x_pad = pad_at_rest(t, columns, _REST_BEFORE, after)
    targets = forcing_targets(t_pad, x_pad, tau, alpha_z, beta_z)[_REST_BEFORE:]
    s = phase(t_pad[_REST_BEFORE:] - t[0], tau, alpha_s)
    psi, total = _shifted_activations(s, centres, widths)  # normalised activations: psi / total
    numerator = psi.T @ ((s / total)[:, None] * targets)
    denominator = psi.T @ (s * s / total)
    weights = (numerator / denominator[:, None]).reshape(n_basis, *shape[:-2], shape[-1])
    return np.moveaxis(weights, 0, -2)


def discretize(tau: float, alpha_z: float, beta_z: float, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Exact zero-order-hold discretisation (Phi, Gamma) of the error dynamics z = [x - g, x'] [m, m/s]::

        z' = [[0, 1], [-alpha_z beta_z / tau^2, -alpha_z / tau]] z + [0, 1 / tau^2] f
        z_{k+1} = Phi z_k + Gamma f_k
    """
    from scipy.linalg import expm

    a = np.array([[0.0, 1.0], [-alpha_z * beta_z / tau**2, -alpha_z / tau]])
    block = np.zeros((3, 3))
    block[:2, :2] = a
    block[1, 2] = 1.0 / tau**2
    exp_block = expm(block * dt)
    return exp_block[:2, :2], exp_block[:2, 2]


def integrate(start: np.ndarray, goal: np.ndarray, force: np.ndarray, tau: float, alpha_z: float, beta_z: float,
              dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Positions and DMP velocities v = tau x' at M = len(force) samples, both (M, D), starting at rest.

    ``force[k]`` is the forcing term held over the step k -> k+1 (the last row is unused). Each component
    of the recursion z_{k+1} = Phi z_k + Gamma f_k is an IIR filter of f with the denominator
    det(I - Phi q^-1) = 1 - tr(Phi) q^-1 + det(Phi) q^-2; the filters start at k = 2 from the first two
    states, computed directly, so no step runs backwards in time (which would be unstable when dt >> tau).
    """
    from scipy.signal import lfilter  # imported here: scipy.signal takes a second to import

    phi, gamma = discretize(tau, alpha_z, beta_z, dt)
    a = np.array([1.0, -np.trace(phi), np.linalg.det(phi)])
    states = np.empty((2, *force.shape))  # [x - g, x'] at every sample
    states[:, 0] = np.vstack([start - goal, np.zeros_like(start)])
    if len(force) > 1:
        states[:, 1] = phi @ states[:, 0] + gamma[:, None] * force[0]
    if len(force) > 2:
        for row, other in ((0, 1), (1, 0)):
            # numerator of component `row` of (qI - Phi)^-1 Gamma, in powers of q^-1
            b = np.array([0.0, gamma[row], phi[row, other] * gamma[other] - phi[other, other] * gamma[row]])
            y0, y1 = states[row, 0], states[row, 1]
            zi = np.vstack([b[1] * force[1] + b[2] * force[0] - a[1] * y1 - a[2] * y0, b[2] * force[1] - a[2] * y1])
            states[row, 2:] = lfilter(b, a, force[2:], axis=0, zi=zi)[0]
    return goal + states[0], tau * states[1]


def converged_length(position: np.ndarray, velocity: np.ndarray, goal: np.ndarray, min_length: int,
                     tol: float) -> int:
    """Number of samples to keep: the first index >= ``min_length`` - 1 from which on |x - g| < tol and
    |v| < tol in every dimension (all samples when that never happens within the horizon)."""
    ok = (np.abs(position - goal) < tol).all(axis=1) & (np.abs(velocity) < tol).all(axis=1)
    # ok_from[k]: converged at k and at every later sample of the horizon
    ok_from = np.flip(np.logical_and.accumulate(np.flip(ok)))
    start = max(min_length - 1, 0)
    hits = np.flatnonzero(ok_from[start:])
    return len(position) if hits.size == 0 else start + int(hits[0]) + 1
