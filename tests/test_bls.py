"""Broad Learning System: incremental learning equals the batch ridge solution, in both regimes, and persists."""

from __future__ import annotations

import io
import json
import zipfile

import numpy as np
import pytest
from threadpoolctl import threadpool_limits

from skilldsl.errors import ModelError, UserError
from skilldsl.learning import BLSInputError, BroadLearningSystem, NotFittedError, OutOfRangeError, load_bls

EXACT = 1e-8


@pytest.fixture(autouse=True)
def one_blas_thread():
    """Small matrices on a shared 2-core machine: BLAS threads only add contention."""
    with threadpool_limits(limits=1):
        yield


def make_data(n: int, d: int = 6, seed: int = 1) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    X = rng.uniform(-1.0, 1.0, size=(n, d))
    Y = np.column_stack([np.sin(3.0 * X).sum(axis=1), np.cos(2.0 * X).sum(axis=1)])
    return X, Y


def batch_ridge(model: BroadLearningSystem, X: np.ndarray, Y: np.ndarray) -> np.ndarray:
    """Independent reference: min ||A W - Ys||^2 + ridge ||W||^2 by SVD least squares on the augmented system,
    with the model's (fixed) nodes and scalers."""
    A = model.transform(X)
    Ys = (Y.reshape(len(X), -1) - model.output_offset_) / model.output_scale_
    L = A.shape[1]
    augmented = np.vstack([A, np.sqrt(model.ridge) * np.eye(L)])
    targets = np.vstack([Ys, np.zeros((L, Ys.shape[1]))])
    return np.linalg.lstsq(augmented, targets, rcond=None)[0]


def relative_error(W: np.ndarray, reference: np.ndarray) -> float:
    return float(np.linalg.norm(W - reference) / np.linalg.norm(reference))


# --- incremental learning equals batch ------------------------------------------------------------------
def test_partial_fit_equals_batch_overdetermined():
    X, Y = make_data(600)
    model = BroadLearningSystem().fit(X[:300], Y[:300])
    assert model.n_nodes_ == 200 and model.n_samples_seen_ == 300
    for start in range(300, 600, 50):
        model.partial_fit(X[start:start + 50], Y[start:start + 50])
    assert model.n_samples_seen_ == 600
    assert relative_error(model.coef_, batch_ridge(model, X, Y)) < EXACT


def test_500_single_updates_from_5_samples_stay_bounded_and_equal_batch():
    X, Y = make_data(505)
    unseen, _ = make_data(20, seed=7)
    model = BroadLearningSystem().fit(X[:5], Y[:5])
    assert model.n_samples_seen_ < model.n_nodes_            # starts underdetermined
    largest = 0.0
    for i in range(5, 505):
        model.partial_fit(X[i:i + 1], Y[i:i + 1])
        largest = max(largest, float(np.abs(model.predict(unseen)).max()))
        if i % 100 == 0:
            assert relative_error(model.coef_, batch_ridge(model, X[:i + 1], Y[:i + 1])) < EXACT
    assert largest < 10.0 * np.abs(Y).max()                   # a naive Greville update reaches 1e11 here
    assert relative_error(model.coef_, batch_ridge(model, X, Y)) < EXACT
    assert np.sqrt(np.mean((model.predict(X) - Y) ** 2)) < 0.5 * Y.std()


def test_a_single_first_sample_is_enough():
    X, Y = make_data(40)
    model = BroadLearningSystem(n_enhancement=30).fit(X[:1], Y[:1])
    np.testing.assert_allclose(model.predict(X[:1]), Y[:1], atol=1e-4)    # near-interpolation, tiny ridge
    for i in range(1, 40):
        model.partial_fit(X[i:i + 1], Y[i:i + 1])
    assert relative_error(model.coef_, batch_ridge(model, X, Y)) < EXACT


def test_chunked_updates_in_any_order_give_the_same_weights():
    X, Y = make_data(400)
    rng = np.random.default_rng(3)
    sizes = [1, 7, 2, 40, 13, 100, 3, 64, 1, 99]                # 330 samples after a 70-sample fit
    forward = BroadLearningSystem(n_enhancement=60).fit(X[:70], Y[:70])
    start = 70
    for size in sizes:
        forward.partial_fit(X[start:start + size], Y[start:start + size])
        start += size
    shuffled = BroadLearningSystem(n_enhancement=60).fit(X[:70], Y[:70])
    order = 70 + rng.permutation(330)
    for chunk in np.array_split(order, 17):
        shuffled.partial_fit(X[chunk], Y[chunk])
    reference = batch_ridge(forward, X, Y)
    assert relative_error(forward.coef_, reference) < EXACT
    assert relative_error(shuffled.coef_, reference) < EXACT


def test_tiny_ridge_stays_exact_with_tanh_features_and_predicts_exactly_with_linear_ones():
    X, Y = make_data(305)
    for activation in ("tanh", "linear"):
        model = BroadLearningSystem(ridge=1e-8, feature_activation=activation).fit(X[:5], Y[:5])
        for i in range(5, 305):
            model.partial_fit(X[i:i + 1], Y[i:i + 1])
        reference = batch_ridge(model, X, Y)
        fitted = model.transform(X) @ reference * model.output_scale_ + model.output_offset_
        np.testing.assert_allclose(model.predict(X), fitted, rtol=0, atol=1e-9 * np.abs(Y).max())
        if activation == "tanh":
            assert relative_error(model.coef_, reference) < EXACT
        else:  # linear Z has rank d+1: weights along the null space of A are fixed only by the tiny ridge
            assert relative_error(model.coef_, reference) < 1e-6


def test_update_is_the_papers_equations_17_to_20_on_the_ridge_augmented_matrix():
    X, Y = make_data(30, d=3)
    model = BroadLearningSystem(n_feature_groups=3, nodes_per_group=4, n_enhancement=10, ridge=1e-3)
    model.fit(X[:20], Y[:20])
    A = np.vstack([model.transform(X[:20]), np.sqrt(model.ridge) * np.eye(model.n_nodes_)])
    A_plus = np.linalg.pinv(A)
    A_x = model.transform(X[20:])                              # the paper's A_x^T: new rows
    Y_a = (Y[20:] - model.output_offset_) / model.output_scale_
    D = A_x @ A_plus                                           # eq. 17
    C = A_x - D @ A                                            # eq. 18
    assert np.linalg.norm(C) < 1e-10 * np.linalg.norm(A_x)    # augmented A has full column rank: C = 0
    B = A_plus @ D.T @ np.linalg.inv(np.eye(len(A_x)) + D @ D.T)    # eq. 19, C = 0 branch
    W_star = model.coef_ + B @ (Y_a - A_x @ model.coef_)      # eq. 20
    model.partial_fit(X[20:], Y[20:])
    assert relative_error(model.coef_, W_star) < 1e-10


def test_add_enhancement_nodes_equals_batch_with_the_larger_node_set():
    X, Y = make_data(300)
    model = BroadLearningSystem(n_enhancement=40).fit(X[:150], Y[:150]).partial_fit(X[150:], Y[150:])
    before = model.predict(X)
    objective_before = ridge_objective(model, X, Y)
    model.add_enhancement_nodes(60)
    assert model.n_nodes_ == 100 + 100 and model.enhancement_weights_.shape == (101, 100)
    assert relative_error(model.coef_, batch_ridge(model, X, Y)) < EXACT
    assert ridge_objective(model, X, Y) <= objective_before * (1 + 1e-12)
    assert not np.allclose(model.predict(X), before)
    X2, Y2 = make_data(50, seed=9)
    model.partial_fit(X2, Y2)
    assert relative_error(model.coef_, batch_ridge(model, np.vstack([X, X2]), np.vstack([Y, Y2]))) < EXACT


def ridge_objective(model: BroadLearningSystem, X: np.ndarray, Y: np.ndarray) -> float:
    residual = model.transform(X) @ model.coef_ - (Y - model.output_offset_) / model.output_scale_
    return float((residual ** 2).sum() + model.ridge * (model.coef_ ** 2).sum())


# --- the network ----------------------------------------------------------------------------------------
def test_learns_sin_to_low_error():
    X = np.linspace(-np.pi, np.pi, 200)[:, None]
    model = BroadLearningSystem().fit(X[::2], np.sin(X[::2, 0])).partial_fit(X[1::2], np.sin(X[1::2, 0]))
    grid = np.linspace(-3.0, 3.0, 333)[:, None]
    prediction = model.predict(grid)
    assert prediction.shape == (333,)
    assert np.sqrt(np.mean((prediction - np.sin(grid[:, 0])) ** 2)) < 5e-3
    assert model.score(grid, np.sin(grid[:, 0])) > 0.999


def test_enhancement_weights_are_orthogonal_and_shrunk_and_features_span_unit_range():
    X, Y = make_data(80)
    model = BroadLearningSystem(n_enhancement=50, shrinkage=0.6).fit(X, Y)
    W = model.enhancement_weights_
    gram = W.T @ W
    np.testing.assert_allclose(gram, gram[0, 0] * np.eye(50), atol=1e-12 * gram[0, 0])
    Z = model.transform(X)[:, :100]                            # linear features: Z is the pre-activation
    assert np.abs(np.hstack([Z, np.ones((80, 1))]) @ W).max() == pytest.approx(0.6)
    np.testing.assert_allclose(Z.min(axis=0), -1.0, atol=1e-12)
    np.testing.assert_allclose(Z.max(axis=0), 1.0, atol=1e-12)


def test_scalers_stay_fixed_across_partial_fit():
    X, Y = make_data(100)
    model = BroadLearningSystem(input_scaling="minmax").fit(X[:50], Y[:50])
    frozen = [model.input_offset_.copy(), model.input_scale_.copy(), model.output_offset_.copy()]
    model.partial_fit(X[50:] * 3.0 + 2.0, Y[50:] + 5.0)
    for before, after in zip(frozen, [model.input_offset_, model.input_scale_, model.output_offset_],
                             strict=True):
        np.testing.assert_array_equal(before, after)


def test_sparse_autoencoder_refines_features_and_stays_exact():
    X, Y = make_data(250)
    plain = BroadLearningSystem(n_enhancement=50).fit(X[:100], Y[:100])
    sparse = BroadLearningSystem(n_enhancement=50, sparse_autoencoder=True).fit(X[:100], Y[:100])
    assert not np.allclose(plain.feature_weights_, sparse.feature_weights_)
    assert np.count_nonzero(sparse.feature_weights_[:-1] == 0.0) > 0     # lasso zeroes some input weights
    sparse.partial_fit(X[100:], Y[100:])
    assert relative_error(sparse.coef_, batch_ridge(sparse, X, Y)) < EXACT
    assert sparse.score(X, Y) > 0.8


def test_same_seed_same_model_other_seed_other_model():
    X, Y = make_data(60)
    a = BroadLearningSystem(seed=4).fit(X, Y).predict(X)
    np.testing.assert_array_equal(a, BroadLearningSystem(seed=4).fit(X, Y).predict(X))
    assert not np.allclose(a, BroadLearningSystem(seed=5).fit(X, Y).predict(X))


def test_partial_fit_on_a_new_model_fits_and_params_round_trip():
    X, Y = make_data(40)
    model = BroadLearningSystem(n_enhancement=20).partial_fit(X, Y)
    np.testing.assert_array_equal(model.predict(X), BroadLearningSystem(n_enhancement=20).fit(X, Y).predict(X))
    assert model.get_params()["n_enhancement"] == 20
    assert repr(model) == "BroadLearningSystem(n_enhancement=20)"
    assert model.set_params(ridge=1e-3).ridge == 1e-3


def test_out_of_range_clips_or_raises_outside_the_range_of_the_outputs_trained_on():
    X, Y = make_data(30)
    far = 3.0 * X[:5] + 4.0                     # inputs far outside the data: the network extrapolates
    allowed = BroadLearningSystem(n_enhancement=20).fit(X, Y)
    raw = allowed.predict(far)
    low, high = allowed.output_range_
    np.testing.assert_allclose(low, Y.min(axis=0), rtol=1e-12)
    np.testing.assert_allclose(high, Y.max(axis=0), rtol=1e-12)
    assert np.any((raw < low) | (raw > high))   # the case the option is for
    clipped = BroadLearningSystem(n_enhancement=20, out_of_range="clip").fit(X, Y)
    np.testing.assert_array_equal(clipped.predict(far), np.clip(raw, low, high))
    np.testing.assert_array_equal(clipped.predict(X), np.clip(allowed.predict(X), low, high))
    np.testing.assert_array_equal(clipped.predict(far, out_of_range="allow"), raw)
    refusing = BroadLearningSystem(n_enhancement=20, out_of_range="raise").fit(X, Y)
    with pytest.raises(OutOfRangeError, match=r"output \d = .* outside the range of the outputs trained on"):
        refusing.predict(far)
    inside = refusing.bound(np.array([(low + high) / 2]))
    np.testing.assert_array_equal(inside, [(low + high) / 2])
    with pytest.raises(BLSInputError, match="out_of_range must be one of allow, clip, raise"):
        refusing.predict(X, out_of_range="wrap")
    with pytest.raises(UserError, match="out_of_range"):
        BroadLearningSystem(out_of_range="wrap").fit(X, Y)


def test_the_output_range_grows_with_every_sample_learnt():
    X, Y = make_data(40)
    model = BroadLearningSystem(n_enhancement=20, out_of_range="clip").fit(X[:10], Y[:10])
    before = model.output_range_
    model.partial_fit(X[10:], Y[10:])
    low, high = model.output_range_
    np.testing.assert_allclose(low, Y.min(axis=0), rtol=1e-12)
    np.testing.assert_allclose(high, Y.max(axis=0), rtol=1e-12)
    assert np.all(low <= before[0]) and np.all(high >= before[1])


# --- persistence ----------------------------------------------------------------------------------------
def test_save_load_round_trip_gives_identical_predictions_and_updates(tmp_path):
    X, Y = make_data(120)
    model = BroadLearningSystem(n_enhancement=30, feature_activation="tanh").fit(X[:60], Y[:60])
    model.add_enhancement_nodes(5)
    path = tmp_path / "models" / "bls.zip"
    model.save(path)
    loaded = BroadLearningSystem.load(path)
    assert loaded.get_params() == model.get_params()
    np.testing.assert_array_equal(loaded.predict(X), model.predict(X))
    model.partial_fit(X[60:], Y[60:])
    loaded.partial_fit(X[60:], Y[60:])
    np.testing.assert_array_equal(loaded.predict(X), model.predict(X))
    loaded.add_enhancement_nodes(3)
    model.add_enhancement_nodes(3)
    np.testing.assert_array_equal(load_bls(_saved(loaded, tmp_path)).predict(X), model.predict(X))


def _saved(model: BroadLearningSystem, folder) -> str:
    path = folder / "again.zip"
    model.save(path)
    return str(path)


def test_one_dimensional_targets_round_trip(tmp_path):
    X = np.linspace(0.0, 1.0, 30)[:, None]
    model = BroadLearningSystem(n_enhancement=10).fit(X, X[:, 0] ** 2)
    model.save(tmp_path / "m.zip")
    assert load_bls(tmp_path / "m.zip").predict(X).shape == (30,)
    assert BroadLearningSystem(n_enhancement=10).fit(X, X ** 2).predict(X).shape == (30, 1)


def _rewrite(source, target, *, meta=None, drop=(), replace=None):
    with zipfile.ZipFile(source) as archive:
        members = {name: archive.read(name) for name in archive.namelist()}
    if meta is not None:
        members["meta.json"] = json.dumps(meta).encode()
    for name in drop:
        members.pop(name)
    for name, array in (replace or {}).items():
        buffer = io.BytesIO()
        np.save(buffer, array)
        members[name] = buffer.getvalue()
    with zipfile.ZipFile(target, "w") as archive:
        for name, data in members.items():
            archive.writestr(name, data)


@pytest.mark.parametrize("damage", ["missing", "garbage", "no_meta", "foreign", "version", "no_array",
                                    "bad_shape", "bad_param", "pickled"])
def test_corrupt_or_foreign_files_raise_model_error(tmp_path, damage):
    X, Y = make_data(20)
    good = tmp_path / "good.zip"
    BroadLearningSystem(n_enhancement=5).fit(X, Y).save(good)
    bad = tmp_path / "bad.zip"
    meta = json.loads(zipfile.ZipFile(good).read("meta.json"))
    if damage == "garbage":
        bad.write_bytes(b"PK\x03\x04 definitely not a zip archive")
    elif damage == "no_meta":
        _rewrite(good, bad, drop=["meta.json"])
    elif damage == "foreign":
        _rewrite(good, bad, meta={**meta, "format": "skilldsl-encoder"})
    elif damage == "version":
        _rewrite(good, bad, meta={**meta, "format_version": 99})
    elif damage == "no_array":
        _rewrite(good, bad, drop=["coef_.npy"])
    elif damage == "bad_shape":
        _rewrite(good, bad, replace={"coef_.npy": np.zeros((3, 2))})
    elif damage == "bad_param":
        _rewrite(good, bad, meta={**meta, "params": {**meta["params"], "enhancement_activation": "swish"}})
    elif damage == "pickled":
        _rewrite(good, bad, replace={"coef_.npy": np.array([{"a": 1}], dtype=object)})
    with pytest.raises(ModelError) as info:
        load_bls(bad)
    assert str(info.value).startswith(str(bad)) and "error:" in str(info.value)


# --- input validation -----------------------------------------------------------------------------------
def test_invalid_inputs_give_clear_errors():
    X, Y = make_data(30, d=3)
    with pytest.raises(NotFittedError, match="not fitted"):
        BroadLearningSystem().predict(X)
    with pytest.raises(BLSInputError, match=r"2-D.*reshape\(-1, 1\)"):
        BroadLearningSystem().fit(X[:, 0], Y)
    with pytest.raises(BLSInputError, match="30 samples but Y has 29"):
        BroadLearningSystem().fit(X, Y[:29])
    with pytest.raises(BLSInputError, match="NaN"):
        BroadLearningSystem().fit(np.where(X > 0.9, np.nan, X), Y)
    with pytest.raises(BLSInputError, match="empty"):
        BroadLearningSystem().fit(X[:0], Y[:0])
    with pytest.raises(BLSInputError, match="feature_activation must be one of"):
        BroadLearningSystem(feature_activation="swish").fit(X, Y)
    with pytest.raises(BLSInputError, match="ridge must be a positive number"):
        BroadLearningSystem(ridge=0.0).fit(X, Y)
    with pytest.raises(BLSInputError, match="Y must be a numeric array"):
        BroadLearningSystem().fit(X, np.array(["a"] * 30))
    with pytest.raises(BLSInputError, match="n_enhancement must be an integer >= 1"):
        BroadLearningSystem(n_enhancement=2.5).fit(X, Y)
    model = BroadLearningSystem(n_enhancement=10).fit(X, Y)
    with pytest.raises(BLSInputError, match="X has 4 features per sample but the model was fitted with 3"):
        model.predict(np.zeros((2, 4)))
    with pytest.raises(BLSInputError, match="Y has 1 outputs per sample but the model was fitted with 2"):
        model.partial_fit(X[:2], Y[:2, 0])
    with pytest.raises(BLSInputError, match="positive integer"):
        model.add_enhancement_nodes(0)
    error = BLSInputError("x")
    assert isinstance(error, ValueError) and isinstance(error, UserError)
