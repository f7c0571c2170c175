"""The random layers of a Broad Learning System and the triangular factor of its ridge output layer.

Helpers of :mod:`skilldsl.learning.bls`: feature-mapping weights (uniform, optionally refined by a sparse
autoencoder, rescaled to a unit range), orthogonal shrunk enhancement weights, and the QR factor of the
ridge-augmented least-squares problem grown by Householder reflections.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy.linalg import cho_factor, cho_solve
from scipy.linalg.lapack import dtpqrt
from scipy.special import expit

#: lasso penalty and ADMM iterations of the optional sparse-autoencoder refinement of the feature weights
SPARSE_PENALTY = 1e-3
SPARSE_ITERATIONS = 50
#: Householder block size handed to LAPACK tpqrt
_QR_BLOCK = 32
TINY = 1e-12

ACTIVATIONS: dict[str, Callable[[np.ndarray], np.ndarray]] = {
    "linear": lambda v: v,
    "tanh": np.tanh,
    "sigmoid": expit,
    "relu": lambda v: np.maximum(v, 0.0),
}


def with_bias(M: np.ndarray) -> np.ndarray:
    """[M | 1]: M (N, k) with a column of ones appended, so the last weight row acts as the bias."""
    return np.hstack([M, np.ones((M.shape[0], 1))])


# --- node weights ---------------------------------------------------------------------------------------
def feature_weights(rng: np.random.Generator, Xs: np.ndarray, nodes: int, sparse: bool) -> np.ndarray:
    """One group's weights (d+1, nodes), biases in the last row: uniform in [-1, 1], optionally refined by
    a sparse autoencoder, then rescaled so each node's pre-activation spans [-1, 1] on ``Xs``."""
    X1 = with_bias(Xs)
    W = rng.uniform(-1.0, 1.0, size=(X1.shape[1], nodes))
    if sparse:
        W = sparse_autoencoder(X1 @ W, X1).T
    pre = X1 @ W
    low, high = pre.min(axis=0), pre.max(axis=0)
    half, mid = (high - low) / 2.0, (high + low) / 2.0
    flat = half <= TINY * np.maximum(1.0, np.abs(mid))
    half, mid = np.where(flat, 1.0, half), np.where(flat, 0.0, mid)
    W = W / half
    W[-1] -= mid / half
    return W


def sparse_autoencoder(A: np.ndarray, X1: np.ndarray) -> np.ndarray:
    """beta (nodes, d+1) minimising 0.5 ||A beta - X1||^2 + SPARSE_PENALTY |beta|_1, by ADMM (rho = 1)."""
    factor = cho_factor(A.T @ A + np.eye(A.shape[1]))
    target = A.T @ X1
    sparse = dual = np.zeros((A.shape[1], X1.shape[1]))
    for _ in range(SPARSE_ITERATIONS):
        beta = cho_solve(factor, target + sparse - dual)
        sparse = np.sign(beta + dual) * np.maximum(np.abs(beta + dual) - SPARSE_PENALTY, 0.0)
        dual = dual + beta - sparse
    return sparse


def orthogonal(rng: np.random.Generator, rows: int, cols: int) -> np.ndarray:
    """A random (rows, cols) matrix with orthonormal columns (or rows, if rows < cols)."""
    M = rng.uniform(-1.0, 1.0, size=(rows, cols))
    return np.linalg.qr(M)[0] if rows >= cols else np.linalg.qr(M.T)[0].T


def enhancement_weights(rng: np.random.Generator, Z: np.ndarray, m: int, shrinkage: float) -> np.ndarray:
    """Orthogonal enhancement weights (n*k+1, m), biases last row, scaled by s / max|[Z | 1] W_e| on ``Z``."""
    W = orthogonal(rng, Z.shape[1] + 1, m)
    peak = float(np.abs(with_bias(Z) @ W).max())
    return W * (shrinkage / peak if peak > TINY else 1.0)


# --- the triangular factor of the ridge-augmented least-squares problem ------------------------------------
def ridge_factor(n_nodes: int, n_outputs: int, ridge: float) -> np.ndarray:
    """R of [[sqrt(ridge) I, 0]]: the factor before any data, (L+p, L+p)."""
    R = np.zeros((n_nodes + n_outputs, n_nodes + n_outputs), order="F")
    R[np.arange(n_nodes), np.arange(n_nodes)] = np.sqrt(ridge)
    return R


def append_rows(R: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """The triangular factor of [R; rows] by Householder reflections (LAPACK tpqrt), O(k n^2) for k rows."""
    n = R.shape[0]
    upper, _, _, info = dtpqrt(0, min(_QR_BLOCK, n), R, np.asfortranarray(rows))
    if info != 0:
        raise np.linalg.LinAlgError(f"LAPACK dtpqrt failed (info={info})")
    return upper
