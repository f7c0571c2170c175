"""Broad Learning System (BLS): random feature and enhancement nodes with a ridge output layer, batch and incremental.

The model of Chen & Liu (2017) as used in the skill-transfer paper (eqs. 14-20)::

    Z_i = phi(X W_ki + b_ki),  i = 1..n        feature-mapping nodes (n groups of ``nodes_per_group``)
    H_j = xi([Z | 1] W_ej),    j = 1..m        enhancement nodes (orthogonal weights, shrinkage-scaled)
    Y   = [Z | H] W = A W                      output weights W: the ridge solution on all data seen

Only W is learned from the data by least squares; the node weights are drawn from ``seed`` (and rescaled once,
at the first fit, from that data). The output layer is kept as the upper-triangular factor R of the QR
decomposition of the ridge-augmented system ``[[A, Y], [sqrt(ridge) I, 0]]``, so that

* :meth:`~BroadLearningSystem.fit` solves ``min ||A W - Y||^2 + ridge ||W||^2`` by QR (never the normal
  equations, whose condition number is the square of A's);
* :meth:`~BroadLearningSystem.partial_fit` appends the new rows ``[A_x, Y_a]`` to R with orthogonal
  (Householder) transformations (LAPACK ``tpqrt``, O(k L^2) for k rows and L nodes). This is the square-root form
  of recursive least squares, i.e. the paper's eqs. 17-20 on the ridge-augmented matrix, whose pseudo-inverse
  is exact and whose ``C`` is always 0: the weights equal the batch solution on all data to rounding, with no
  rank test, whether the model was started from more or from fewer samples than nodes;
* :meth:`~BroadLearningSystem.add_enhancement_nodes` appends new enhancement columns and refactors the output
  layer from the stored (scaled) training data, which gives the batch solution of the larger network.

See docs/bls.md for the derivation.

>>> import numpy as np
>>> X = np.linspace(-3, 3, 200)[:, None]
>>> bls = BroadLearningSystem(seed=0).fit(X[::4], np.sin(X[::4, 0]))
>>> bls = bls.partial_fit(X[1::4], np.sin(X[1::4, 0]))
>>> float(np.abs(bls.predict(X) - np.sin(X[:, 0])).max()) < 0.05
True
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import solve_triangular

from skilldsl.errors import ModelError, UserError
from skilldsl.estimator import Estimator, NotFittedError, parameter_constraints  # noqa: F401 - NotFittedError: exported
from skilldsl.files.archive import read_archive, write_archive
from skilldsl.learning._bls_layers import (
    ACTIVATIONS,
    TINY,
    append_rows,
    enhancement_weights,
    feature_weights,
    ridge_factor,
    with_bias,
)
from skilldsl.learning.params import BLS_PARAMS, OUT_OF_RANGE

FORMAT = "skilldsl-bls"
FORMAT_VERSION = 1
_LEARNED = ("n_features_in_", "n_outputs_", "output_ndim_", "n_samples_seen_", "input_offset_", "input_scale_",
            "output_offset_", "output_scale_", "feature_weights_", "enhancement_weights_", "enhancement_groups_",
            "factor_", "coef_", "training_inputs_", "training_outputs_")


class BLSInputError(UserError, ValueError):
    """Data or hyperparameters a Broad Learning System cannot use (wrong shape, NaN, unknown activation...)."""


class OutOfRangeError(ValueError):
    """A prediction outside the range of the outputs trained on, from a model with ``out_of_range="raise"``."""


class BroadLearningSystem(Estimator):
    """A Broad Learning System regressor with exact incremental learning (scikit-learn conventions).

    Parameters
    ----------
    n_feature_groups, nodes_per_group:
        n groups of feature-mapping nodes Z_i (eq. 14); ``n_feature_groups * nodes_per_group`` nodes in all.
    n_enhancement:
        number m of enhancement nodes H (eq. 15) created by :meth:`fit`.
    ridge:
        the L2 penalty lambda > 0 of the output weights (in the units of the scaled outputs). The default
        1e-6 is small next to the scale of the layer A (entries of order 1) so the fit is nearly the
        least-squares one, while keeping the condition number of the triangular factor near 1e5 (that of
        ``A^T A + lambda I`` near 1e10) so weights stay of moderate size and batch and incremental solutions
        agree to ~1e-10 (see docs/bls.md).
    shrinkage:
        s in (0, inf): the enhancement pre-activations are scaled by ``s / max|[Z | 1] W_e|`` on the data
        present when the nodes are created.
    feature_activation, enhancement_activation:
        phi and xi, names from :data:`ACTIVATIONS` ("linear", "tanh", "sigmoid", "relu").
    sparse_autoencoder:
        refine each group's random feature weights with a lasso (ADMM) autoencoder as in Chen & Liu (2017).
    input_scaling, output_scaling:
        "zscore", "minmax" (to [-1, 1]) or "none"; computed at the first fit and then fixed.
    out_of_range:
        what :meth:`predict` does with an output outside the range of the outputs trained on (``output_range_``,
        per output, every sample seen): ``"allow"`` returns it (an unregularised extrapolation), ``"clip"``
        clips it to the range, ``"raise"`` raises :class:`OutOfRangeError`. A network fitted on a few samples
        extrapolates wildly just outside them; a correction learnt from offsets of a few millimetres should
        not send a robot centimetres away.
    seed:
        non-negative integer; all random node weights derive from it.

    Learned attributes (after :meth:`fit`) end in ``_``: ``coef_`` (L, p) the output weights W in scaled
    units, ``factor_`` the triangular factor R, ``feature_weights_`` (d+1, n*k) with the biases in the last
    row, ``enhancement_weights_`` (n*k+1, m), ``training_inputs_`` / ``training_outputs_`` (scaled data seen),
    ``n_samples_seen_``, the scalers ``input_offset_``, ``input_scale_``, ``output_offset_``, ``output_scale_``.
    """

    def __init__(self, n_feature_groups: int = 10, nodes_per_group: int = 10, n_enhancement: int = 100,
                 ridge: float = 1e-6, shrinkage: float = 0.8, feature_activation: str = "linear",
                 enhancement_activation: str = "tanh", sparse_autoencoder: bool = False,
                 input_scaling: str = "zscore", output_scaling: str = "zscore", out_of_range: str = "allow",
                 seed: int = 0):
        self.n_feature_groups = n_feature_groups
        self.nodes_per_group = nodes_per_group
        self.n_enhancement = n_enhancement
        self.ridge = ridge
        self.shrinkage = shrinkage
        self.feature_activation = feature_activation
        self.enhancement_activation = enhancement_activation
        self.sparse_autoencoder = sparse_autoencoder
        self.input_scaling = input_scaling
        self.output_scaling = output_scaling
        self.out_of_range = out_of_range
        self.seed = seed

    # --- scikit-learn plumbing (get_params, set_params, clone and repr are scikit-learn's) --------------------
    _params = BLS_PARAMS
    _parameter_constraints = parameter_constraints(BLS_PARAMS)
    _kind = "BLS"
    _fitted_attribute = "coef_"

    def _unknown_parameter(self, name: str, names: list[str]) -> Exception:
        return BLSInputError(f"BroadLearningSystem has no hyperparameter {name!r} (has: {', '.join(names)})")

    @property
    def is_fitted(self) -> bool:
        return hasattr(self, "coef_")

    @property
    def output_range_(self) -> tuple[np.ndarray, np.ndarray]:
        """(low, high), each (p,): the smallest and largest value of each output among the samples seen."""
        self._check_fitted()
        outputs = self.training_outputs_ * self.output_scale_ + self.output_offset_
        return outputs.min(axis=0), outputs.max(axis=0)

    @property
    def n_nodes_(self) -> int:
        """L, the number of columns of A = [Z | H]."""
        return self.coef_.shape[0]

    # --- learning ----------------------------------------------------------------------------------------
    def fit(self, X, Y) -> BroadLearningSystem:
        """Build the network for inputs X (N, d) and targets Y (N,) or (N, p) and solve the output weights.

        Draws the node weights from ``seed``, computes the input/output scalers, the feature-node ranges and the
        enhancement shrinkage from this data (fixed from now on) and solves the ridge problem. Returns self.
        """
        self._check_hyperparameters()
        X, Y, output_ndim = _check_data(X, Y)
        self.n_features_in_, self.n_outputs_, self.output_ndim_ = X.shape[1], Y.shape[1], output_ndim
        self.input_offset_, self.input_scale_ = _scaler(X, self.input_scaling)
        self.output_offset_, self.output_scale_ = _scaler(Y, self.output_scaling)
        Xs, Ys = self._scale(X, Y)
        self.feature_weights_ = np.hstack([
            feature_weights(np.random.default_rng([self.seed, 0, i]), Xs, self.nodes_per_group,
                            self.sparse_autoencoder)
            for i in range(self.n_feature_groups)])
        Z = self._features(Xs)
        self.enhancement_weights_ = enhancement_weights(np.random.default_rng([self.seed, 1, 0]), Z,
                                                        self.n_enhancement, self.shrinkage)
        self.enhancement_groups_ = np.array([self.n_enhancement], dtype=np.int64)
        self.training_inputs_, self.training_outputs_ = Xs, Ys
        self.n_samples_seen_ = X.shape[0]
        self.factor_ = append_rows(ridge_factor(self._layer_size(), self.n_outputs_, self.ridge),
                                   np.hstack([self._layer(Xs, Z), Ys]))
        self._solve()
        return self

    def partial_fit(self, X, Y) -> BroadLearningSystem:
        """Learn from new samples X_a (k, d), Y_a (k, p) without refitting (eqs. 17-20); fit() if not fitted.

        Afterwards ``coef_`` equals the ridge solution on every sample seen so far (to rounding), with the
        node weights and scalers of the first fit. Costs O(k L^2 + L^2 p), independent of the samples seen.
        """
        if not self.is_fitted:
            return self.fit(X, Y)
        X, Y = self._check_new_data(X, Y)
        Xs, Ys = self._scale(X, Y)
        self.factor_ = append_rows(self.factor_, np.hstack([self._layer(Xs), Ys]))
        self.training_inputs_ = np.vstack([self.training_inputs_, Xs])
        self.training_outputs_ = np.vstack([self.training_outputs_, Ys])
        self.n_samples_seen_ += X.shape[0]
        self._solve()
        return self

    def add_enhancement_nodes(self, n: int) -> BroadLearningSystem:
        """Append n enhancement nodes (a new orthogonal group, shrinkage from all data seen) and re-solve W.

        The output layer is refactored from the stored training data, so ``coef_`` is exactly the batch
        ridge solution of the enlarged network. Costs O(N L^2) for N samples seen.
        """
        self._check_fitted()
        if not isinstance(n, (int, np.integer)) or isinstance(n, bool) or n < 1:
            raise BLSInputError(f"add_enhancement_nodes needs a positive integer, got {n!r}")
        Z = self._features(self.training_inputs_)
        group = len(self.enhancement_groups_)
        new = enhancement_weights(np.random.default_rng([self.seed, 1, group]), Z, int(n), self.shrinkage)
        self.enhancement_weights_ = np.hstack([self.enhancement_weights_, new])
        self.enhancement_groups_ = np.append(self.enhancement_groups_, int(n))
        A = self._layer(self.training_inputs_, Z)
        self.factor_ = append_rows(ridge_factor(A.shape[1], self.n_outputs_, self.ridge),
                                   np.hstack([A, self.training_outputs_]))
        self._solve()
        return self

    # --- prediction --------------------------------------------------------------------------------------
    def predict(self, X, out_of_range: str | None = None) -> np.ndarray:
        """Outputs (N,) or (N, p), in the units of the Y given to fit, for inputs X (N, d).

        ``out_of_range`` ("allow", "clip", "raise"; default the model's own) says what happens to an output
        outside ``output_range_``: see the class docstring and :meth:`bound`.
        """
        self._check_fitted()
        Xs = (self._check_X(X) - self.input_offset_) / self.input_scale_
        Ys = self._layer(Xs) @ self.coef_
        Y = self.bound(Ys * self.output_scale_ + self.output_offset_, out_of_range)
        return Y[:, 0] if self.output_ndim_ == 1 else Y

    def bound(self, Y, out_of_range: str | None = None) -> np.ndarray:
        """``Y`` (N, p) with ``out_of_range`` applied (default the model's own): unchanged ("allow"), clipped to
        ``output_range_`` ("clip"), or :class:`OutOfRangeError` naming the first output outside it ("raise")."""
        mode = self.out_of_range if out_of_range is None else out_of_range
        if mode not in OUT_OF_RANGE:
            raise BLSInputError(f"out_of_range must be one of {', '.join(OUT_OF_RANGE)}, not {mode!r}")
        Y = np.asarray(Y, dtype=float).reshape(-1, self.n_outputs_)
        if mode == "allow":
            return Y
        low, high = self.output_range_
        if mode == "clip":
            return np.clip(Y, low, high)
        outside = np.argwhere((Y < low) | (Y > high))
        if len(outside):
            row, column = outside[0]
            raise OutOfRangeError(f"output {column} = {Y[row, column]:.4g} is outside the range of the outputs "
                                  f"trained on, [{low[column]:.4g}, {high[column]:.4g}]")
        return Y

    def transform(self, X) -> np.ndarray:
        """The layer A = [Z | H] (N, L) for raw inputs X (N, d): what the output weights multiply."""
        self._check_fitted()
        return self._layer((self._check_X(X) - self.input_offset_) / self.input_scale_)

    def score(self, X, Y) -> float:
        """Coefficient of determination R^2 of predict(X) against Y (averaged over outputs)."""
        Y = np.asarray(Y, dtype=float).reshape(len(X), -1)
        P = self.predict(X).reshape(len(X), -1)
        total = ((Y - Y.mean(axis=0)) ** 2).sum(axis=0)
        return float(np.mean(1.0 - ((Y - P) ** 2).sum(axis=0) / np.where(total > 0, total, 1.0)))

    # --- persistence -------------------------------------------------------------------------------------
    def save(self, path) -> None:
        """Write the fitted model to ``path``: a zip of .npy arrays and a JSON header (no pickle)."""
        self._check_fitted()
        meta = {"format": FORMAT, "format_version": FORMAT_VERSION, "params": self.get_params()}
        write_archive(path, meta, {name: getattr(self, name) for name in _LEARNED})

    @classmethod
    def load(cls, path) -> BroadLearningSystem:
        """Read a model written by :meth:`save` (same as :func:`load_bls`)."""
        return load_bls(path)

    # --- internals ---------------------------------------------------------------------------------------
    def _check_hyperparameters(self) -> None:
        """BLSInputError for the first hyperparameter :data:`~skilldsl.learning.params.BLS_PARAMS` refuses."""
        try:
            self.check_params()
        except UserError as error:
            raise BLSInputError(error.message) from None

    def _check_fitted(self) -> None:
        self.check_fitted("this BroadLearningSystem is not fitted yet: call fit(X, Y) first")

    def _check_X(self, X) -> np.ndarray:
        X = _as_matrix(X, "X")
        if X.shape[1] != self.n_features_in_:
            raise BLSInputError(f"X has {X.shape[1]} features per sample but the model was fitted with "
                                f"{self.n_features_in_}")
        return X

    def _check_new_data(self, X, Y) -> tuple[np.ndarray, np.ndarray]:
        X, Y, _ = _check_data(X, Y)
        self._check_X(X)
        if Y.shape[1] != self.n_outputs_:
            raise BLSInputError(f"Y has {Y.shape[1]} outputs per sample but the model was fitted with "
                                f"{self.n_outputs_}")
        return X, Y

    def _scale(self, X: np.ndarray, Y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return (X - self.input_offset_) / self.input_scale_, (Y - self.output_offset_) / self.output_scale_

    def _features(self, Xs: np.ndarray) -> np.ndarray:
        """Z (N, n*k) for scaled inputs (eq. 14)."""
        return ACTIVATIONS[self.feature_activation](with_bias(Xs) @ self.feature_weights_)

    def _layer(self, Xs: np.ndarray, Z: np.ndarray | None = None) -> np.ndarray:
        """A = [Z | H] (N, L) for scaled inputs (eqs. 14-16); Z may be passed if already computed."""
        Z = self._features(Xs) if Z is None else Z
        H = ACTIVATIONS[self.enhancement_activation](with_bias(Z) @ self.enhancement_weights_)
        return np.hstack([Z, H])

    def _layer_size(self) -> int:
        return self.feature_weights_.shape[1] + self.enhancement_weights_.shape[1]

    def _solve(self) -> None:
        """W = R^-1 (Q^T Y): back substitution in the triangular factor."""
        L = self._layer_size()
        self.coef_ = solve_triangular(self.factor_[:L, :L], self.factor_[:L, L:], lower=False)


def load_bls(path) -> BroadLearningSystem:
    """Read a model written by :meth:`BroadLearningSystem.save`; a corrupt or foreign file raises ModelError."""
    meta, arrays = read_archive(path, FORMAT, FORMAT_VERSION, what="BLS model")
    try:
        model = BroadLearningSystem(**meta.get("params", {}))
        model._check_hyperparameters()
        for name in _LEARNED:
            value = arrays[name]
            setattr(model, name, value.item() if value.ndim == 0 else value)
        _check_consistent(model)
    except (KeyError, ValueError, TypeError, UserError) as exc:
        raise ModelError(f"BLS model file is incomplete or inconsistent ({exc})", str(path)) from None
    return model


def _check_consistent(model: BroadLearningSystem) -> None:
    """Raise ValueError unless the loaded arrays fit together."""
    d, p = int(model.n_features_in_), int(model.n_outputs_)
    nz = model.n_feature_groups * model.nodes_per_group
    L = nz + int(np.sum(model.enhancement_groups_))
    shapes = {"input_offset_": (d,), "input_scale_": (d,), "output_offset_": (p,), "output_scale_": (p,),
              "feature_weights_": (d + 1, nz), "enhancement_weights_": (nz + 1, L - nz),
              "factor_": (L + p, L + p), "coef_": (L, p), "training_inputs_": (model.n_samples_seen_, d),
              "training_outputs_": (model.n_samples_seen_, p)}
    for name, shape in shapes.items():
        value = getattr(model, name)
        if value.shape != shape or value.dtype.kind != "f" or not np.all(np.isfinite(value)):
            raise ValueError(f"{name} has shape {value.shape} and dtype {value.dtype}, expected finite {shape}")
    if model.output_ndim_ not in (1, 2) or (model.output_ndim_ == 1 and p != 1):
        raise ValueError(f"output_ndim_ {model.output_ndim_!r} does not match {p} outputs")


# --- data checks and scaling ----------------------------------------------------------------------------
def _as_matrix(X, name: str) -> np.ndarray:
    try:
        X = np.asarray(X, dtype=float)
    except (TypeError, ValueError):
        raise BLSInputError(f"{name} must be a numeric array") from None
    if X.ndim != 2:
        hint = " (use X.reshape(-1, 1) for a single feature)" if X.ndim == 1 and name == "X" else ""
        raise BLSInputError(f"{name} must be a 2-D array (samples, features), got shape {X.shape}{hint}")
    if X.shape[0] == 0 or X.shape[1] == 0:
        raise BLSInputError(f"{name} is empty (shape {X.shape})")
    if not np.all(np.isfinite(X)):
        raise BLSInputError(f"{name} contains NaN or infinite values")
    return X


def _check_data(X, Y) -> tuple[np.ndarray, np.ndarray, int]:
    """(X (N, d), Y (N, p), ndim of the Y given) with clear errors for bad shapes or values."""
    X = _as_matrix(X, "X")
    ndim = np.ndim(Y)
    Y = _as_matrix(np.reshape(Y, (-1, 1)) if ndim == 1 else Y, "Y")
    if Y.shape[0] != X.shape[0]:
        raise BLSInputError(f"X has {X.shape[0]} samples but Y has {Y.shape[0]}")
    return X, Y, ndim


def _scaler(data: np.ndarray, kind: str) -> tuple[np.ndarray, np.ndarray]:
    """(offset, scale) per column so (data - offset) / scale is z-scored, in [-1, 1], or unchanged."""
    if kind == "zscore":
        offset, scale = data.mean(axis=0), data.std(axis=0)
    elif kind == "minmax":
        low, high = data.min(axis=0), data.max(axis=0)
        offset, scale = (low + high) / 2.0, (high - low) / 2.0
    else:
        offset, scale = np.zeros(data.shape[1]), np.ones(data.shape[1])
    degenerate = scale <= TINY * np.maximum(1.0, np.abs(offset))
    return offset, np.where(degenerate, 1.0, scale)
