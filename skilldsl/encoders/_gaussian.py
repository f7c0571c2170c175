"""Gaussian-mixture math shared by the ``gmr`` and ``tpgmm`` encoders.

Everything is vectorised over query points: a mixture of ``K`` Gaussians in ``D`` dimensions is given by
``weights`` (K,), ``means`` (K, D) and ``covariances`` (K, D, D); queries are (M, d_in) arrays.

* :func:`fit_gmm` fits a mixture with scikit-learn's EM on z-scored data and returns plain arrays in the
  original units (no sklearn object is kept, so models are saved without pickle).
* :func:`select_n_components` picks K at the elbow of the log-likelihood curve.
* :func:`log_responsibilities` and :func:`condition` implement Gaussian mixture regression (GMR).
* :func:`gaussian_product` multiplies Gaussians (the reproduction step of task-parameterised GMMs).

>>> import numpy as np
>>> w, mu, cov = np.ones(1), np.zeros((1, 2)), np.array([[[1.0, 0.5], [0.5, 1.0]]])
>>> mean, var = condition(w, mu, cov, np.array([[2.0]]))
>>> float(mean[0, 0]), float(var[0, 0, 0])
(1.0, 0.75)
"""

from __future__ import annotations

import numpy as np

#: smallest eigenvalue kept in covariances returned by this module (units of the data squared)
EIGEN_FLOOR = 0.0
_LOG_2PI = np.log(2.0 * np.pi)


# --- fitting --------------------------------------------------------------------------------------------
def zscore(data: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Column means and scales of ``data`` (N, D); constant columns get scale 1 (left unscaled)."""
    center = data.mean(axis=0)
    scale = data.std(axis=0)
    scale = np.where(scale > 1e-12 * np.maximum(1.0, np.abs(center)), scale, 1.0)
    return center, scale


def fit_gmm(data: np.ndarray, n_components: int, *, reg_covar: float = 1e-6, max_iter: int = 300,
            tol: float = 1e-4, seed: int = 0, n_init: int = 1,
            init: str = "kmeans") -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """Fit a full-covariance GMM to ``data`` (N, D) by EM on z-scored columns.

    ``init`` chooses EM's starting point: ``"kmeans"`` (scikit-learn's default) or ``"phase"``, one
    component per equal slice of the first column (the phase), started from that slice's mean and
    covariance -- the time-based initialisation of GMR practice (Calinon's ``init_GMM_timeBased``), which
    keeps components local in time so that a sharp stop (a descent ending in a hold) is not averaged
    into one slanted component.
    ``reg_covar`` is added to the diagonal in z-scored units. Returns ``(weights, means, covariances,
    log_likelihood)`` with means and covariances mapped back to the units of ``data`` and the total
    log-likelihood of the z-scored data [nats] (the quantity compared across K by the elbow rule).
    EM runs with one BLAS thread: its matrices are tiny (D x D), and threaded BLAS on them only adds
    synchronisation (on a loaded 2-core machine a 13 x 13 triangular solve took 27 ms instead of 0.08 ms).
    """
    from sklearn.mixture import GaussianMixture  # imported here: sklearn is slow to import
    from threadpoolctl import threadpool_limits  # a dependency of scikit-learn

    center, scale = zscore(data)
    z = (data - center) / scale
    if init not in ("kmeans", "phase"):
        raise ValueError(f"init must be 'kmeans' or 'phase', got {init!r}")
    start = _phase_slices(z, n_components, reg_covar) if init == "phase" else {}
    gmm = GaussianMixture(n_components=n_components, covariance_type="full", reg_covar=reg_covar,
                          max_iter=max_iter, tol=tol, random_state=seed, n_init=n_init, **start)
    with threadpool_limits(limits=1):
        gmm.fit(z)
        log_likelihood = float(gmm.score(z) * len(z))
    means = gmm.means_ * scale + center
    covariances = symmetrize(gmm.covariances_ * scale[None, :, None] * scale[None, None, :])
    return gmm.weights_.copy(), means, covariances, log_likelihood


def _phase_slices(z: np.ndarray, n_components: int, reg_covar: float) -> dict[str, np.ndarray]:
    """Initial weights, means and precisions of one component per equal slice of column 0 of ``z``."""
    edges = np.linspace(z[:, 0].min(), z[:, 0].max(), n_components + 1)
    slot = np.clip(np.searchsorted(edges, z[:, 0], side="right") - 1, 0, n_components - 1)
    dim = z.shape[1]
    weights, means, precisions = [], [], []
    for k in range(n_components):
        members = z[slot == k]
        if len(members) < 2:                  # an empty slice (phases with a gap): start from all data
            members = z
        weights.append(len(members))
        means.append(members.mean(axis=0))
        covariance = np.cov(members, rowvar=False).reshape(dim, dim) + max(reg_covar, 1e-6) * np.eye(dim)
        precisions.append(np.linalg.inv(covariance))
    weights = np.asarray(weights, dtype=float)
    return {"weights_init": weights / weights.sum(), "means_init": np.asarray(means),
            "precisions_init": np.asarray(precisions)}


def elbow_index(values: np.ndarray) -> int:
    """Index of the elbow of an increasing, saturating curve ``values`` (e.g. log-likelihood against K).

    The rule ("kneedle"): make the curve monotone (running maximum, since EM may end in a worse local
    optimum for a larger K), rescale both axes to [0, 1], and take the point farthest above the chord from
    the first to the last point. A curve with no gain (flat) gives index 0.
    """
    values = np.maximum.accumulate(np.asarray(values, dtype=float))
    gain = values[-1] - values[0]
    if len(values) < 2 or gain <= 1e-12 * max(1.0, abs(values[0])):
        return 0
    if len(values) == 2:
        return 1
    x = np.linspace(0.0, 1.0, len(values))
    y = (values - values[0]) / gain
    return int(np.argmax(y - x))


def select_n_components(data: np.ndarray, max_components: int, **fit_kwargs) -> tuple[int, np.ndarray]:
    """K in 1..``max_components`` at the elbow of the log-likelihood curve (see :func:`elbow_index`).

    Returns ``(K, curve)`` with ``curve[k - 1]`` the total log-likelihood of the K = k fit.
    """
    max_components = min(max_components, len(data))
    curve = np.array([fit_gmm(data, k, **fit_kwargs)[3] for k in range(1, max_components + 1)])
    return elbow_index(curve) + 1, curve


# --- regression -----------------------------------------------------------------------------------------
def symmetrize(covariances: np.ndarray) -> np.ndarray:
    """(A + A^T) / 2 over the last two axes."""
    return 0.5 * (covariances + np.swapaxes(covariances, -1, -2))


def clip_psd(covariances: np.ndarray, floor: float = EIGEN_FLOOR) -> np.ndarray:
    """Nearest symmetric matrices with eigenvalues >= ``floor`` (batched over leading axes)."""
    values, vectors = np.linalg.eigh(symmetrize(covariances))
    return symmetrize(np.einsum("...ij,...j,...kj->...ik", vectors, np.maximum(values, floor), vectors))


def log_gaussian(x: np.ndarray, means: np.ndarray, covariances: np.ndarray) -> np.ndarray:
    """log N(x_m | mu_k, S_k) for queries ``x`` (M, d) and K Gaussians: (M, K) array."""
    chol = np.linalg.cholesky(covariances)                               # (K, d, d)
    inv_chol = np.linalg.inv(chol)                                       # tiny: d is the input dimension
    diff = x[:, None, :] - means[None, :, :]                             # (M, K, d)
    white = np.einsum("kij,mkj->mki", inv_chol, diff)
    log_det = 2.0 * np.log(np.diagonal(chol, axis1=-2, axis2=-1)).sum(axis=-1)
    return -0.5 * (np.einsum("mki,mki->mk", white, white) + log_det + x.shape[1] * _LOG_2PI)


def log_responsibilities(weights: np.ndarray, means_in: np.ndarray, covariances_in: np.ndarray,
                         x: np.ndarray) -> np.ndarray:
    """log h_k(x) = log(pi_k N(x | mu_k, S_k) / sum_j pi_j N(x | mu_j, S_j)), by log-sum-exp: (M, K).

    Never underflows to 0/0, even far from every component.
    """
    from scipy.special import logsumexp

    with np.errstate(divide="ignore"):
        log_joint = np.log(weights)[None, :] + log_gaussian(x, means_in, covariances_in)
    return log_joint - logsumexp(log_joint, axis=1, keepdims=True)


def regression_terms(means: np.ndarray, covariances: np.ndarray, n_in: int
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per-component regression matrices A_k = S_yx S_xx^-1 (K, dy, dx), conditional covariances
    S_yy - A_k S_xy (K, dy, dy, clipped PSD) and output means (K, dy); inputs are the first ``n_in`` dims."""
    s_xx = covariances[:, :n_in, :n_in]
    s_yx = covariances[:, n_in:, :n_in]
    gain = np.swapaxes(np.linalg.solve(s_xx, np.swapaxes(s_yx, 1, 2)), 1, 2)   # S_xx symmetric
    cond_cov = clip_psd(covariances[:, n_in:, n_in:] - gain @ np.swapaxes(s_yx, 1, 2))
    return gain, cond_cov, means[:, n_in:]


def condition(weights: np.ndarray, means: np.ndarray, covariances: np.ndarray, x: np.ndarray
              ) -> tuple[np.ndarray, np.ndarray]:
    """Gaussian mixture regression: mean (M, dy) and covariance (M, dy, dy) of p(y | x) at every query.

    The inputs are the first ``x.shape[1]`` dimensions of the mixture. The conditional of a mixture is a
    mixture with responsibilities h_k(x), component means mu_k(x) = mu_y,k + A_k (x - mu_x,k) and
    covariances S_k; its moments are m = sum h_k mu_k(x) and C = sum h_k (S_k + (mu_k(x) - m)(mu_k(x) - m)^T),
    a non-negative combination of PSD matrices, so C is symmetric PSD by construction.
    """
    x = np.atleast_2d(np.asarray(x, dtype=float))
    n_in = x.shape[1]
    resp = np.exp(log_responsibilities(weights, means[:, :n_in], covariances[:, :n_in, :n_in], x))   # (M, K)
    gain, cond_cov, mean_y = regression_terms(means, covariances, n_in)
    diff = x[:, None, :] - means[None, :, :n_in]                                                   # (M, K, dx)
    comp_means = mean_y[None] + np.einsum("kij,mkj->mki", gain, diff)                              # (M, K, dy)
    mean = np.einsum("mk,mki->mi", resp, comp_means)
    spread = comp_means - mean[:, None, :]
    cov = np.einsum("mk,kij->mij", resp, cond_cov) + np.einsum("mk,mki,mkj->mij", resp, spread, spread)
    return mean, symmetrize(cov)


def marginal(means: np.ndarray, covariances: np.ndarray, dims) -> tuple[np.ndarray, np.ndarray]:
    """Means (K, d) and covariances (K, d, d) of the mixture restricted to dimensions ``dims``."""
    dims = np.asarray(dims, dtype=int)
    return means[:, dims], covariances[:, dims[:, None], dims[None, :]]


# --- product of Gaussians -------------------------------------------------------------------------------
def gaussian_product(means: np.ndarray, covariances: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Product of F Gaussians at each of M points: ``means`` (F, M, d), ``covariances`` (F, M, d, d).

    N(mu, S) proportional to prod_f N(mu_f, S_f) with S = (sum S_f^-1)^-1, mu = S sum S_f^-1 mu_f.
    Returns mean (M, d) and symmetric covariance (M, d, d).
    """
    precisions = np.linalg.inv(covariances)                                  # (F, M, d, d)
    precision = symmetrize(precisions.sum(axis=0))
    info = np.einsum("fmij,fmj->mi", precisions, means)
    cov = symmetrize(np.linalg.inv(precision))
    return np.einsum("mij,mj->mi", cov, info), cov
