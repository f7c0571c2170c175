"""BLS nodes: relabelling, the policy data file, and learn-on-success equal to a batch fit on all samples."""

from __future__ import annotations

import numpy as np
import py_trees
import pytest
from threadpoolctl import threadpool_limits

from skilldsl.geometry import Pose
from skilldsl.nodes.bls import (
    BLSLearnOnSuccess,
    BLSPredict,
    PolicySpec,
    PolicyStore,
    load_policy_data,
    relabel_success_offsets,
    save_policy_data,
)
from skilldsl.nodes.context import RunContext

HYPER = (("n_feature_groups", 3), ("nodes_per_group", 4), ("n_enhancement", 10), ("ridge", 1e-3), ("seed", 1))


@pytest.fixture(autouse=True)
def _one_blas_thread():
    with threadpool_limits(1):
        yield


def test_relabel_is_offset_to_the_success_point():
    points = np.array([[0.40, 0.01, 0.05], [0.405, 0.0, 0.05], [0.401, -0.002, 0.04]])
    success = np.array([0.402, 0.001, 0.039])
    labels = relabel_success_offsets(points, success, 2)
    np.testing.assert_allclose(labels, [[0.002, -0.009], [-0.003, 0.001], [0.001, 0.003]], atol=1e-15)
    # the last point moved by its label lands on the success point
    np.testing.assert_allclose(points[:, :2] + labels, np.tile(success[:2], (3, 1)), atol=1e-15)
    with pytest.raises(ValueError):
        relabel_success_offsets(points[:, :1], success, 2)


def test_policy_data_round_trip(tmp_path):
    rng = np.random.default_rng(0)
    X, Y = rng.normal(size=(5, 7)), rng.normal(size=(5, 2))
    save_policy_data(tmp_path / "d.csv", X, Y, ["dx", "dy"])
    X2, Y2 = load_policy_data(tmp_path / "d.csv", ["dx", "dy"])
    np.testing.assert_array_equal(X, X2)
    np.testing.assert_array_equal(Y, Y2)
    with pytest.raises(Exception, match="no column"):
        load_policy_data(tmp_path / "d.csv", ["dz"])


class _Probe:
    """The robot readings the expressions here use: a TCP that the script moves and a changing wrench."""

    def __init__(self):
        self.position = np.array([0.40, 0.0, 0.05])
        self.rng = np.random.default_rng(7)

    def tcp_pose(self) -> Pose:
        return Pose(self.position.copy())

    def wrench(self) -> np.ndarray:
        return self.rng.normal(size=6)

    def force(self) -> np.ndarray:
        return self.wrench()[:3]


class _Scripted(py_trees.behaviour.Behaviour):
    """Fails ``failures`` times, then succeeds; moves the kinematic robot's TCP by ``step`` each time."""

    def __init__(self, robot, failures: int, step):
        super().__init__("scripted")
        self.robot, self.left, self.step = robot, failures, np.asarray(step)

    def update(self):
        self.robot.position = self.robot.position + self.step
        if self.left > 0:
            self.left -= 1
            return py_trees.common.Status.FAILURE
        return py_trees.common.Status.SUCCESS


def _episode(robot, store, spec, failures, step):
    """learn { retry { sequence [predict, scripted] } } on a kinematic robot; returns the tree's status."""
    context = RunContext(robot)
    context.services["bls"] = store
    predict = BLSPredict("predict", spec, [lambda env: env.tcp_pose().position, lambda env: env.force()])
    attempt = py_trees.composites.Sequence("attempt", memory=True,
                                           children=[predict, _Scripted(robot, failures, step)])
    learn = BLSLearnOnSuccess("learn", py_trees.decorators.Retry("retry", attempt, 10), spec,
                              "success_offset", point=lambda env: env.tcp_pose().position)
    predict.recorders = [learn]
    tree = py_trees.trees.BehaviourTree(learn)
    tree.setup(context=context)
    for _ in range(20):
        tree.tick()
        if learn.status != py_trees.common.Status.RUNNING:
            break
    return learn.status


def test_learn_on_success_relabels_and_equals_batch_fit(tmp_path):
    rng = np.random.default_rng(3)
    X0 = rng.normal(size=(6, 6))
    Y0 = rng.normal(scale=1e-3, size=(6, 2))
    save_policy_data(tmp_path / "init.csv", X0, Y0, ["dx", "dy"])
    spec = PolicySpec("p", ("dx", "dy"), HYPER, tmp_path / "init.csv")
    store = PolicyStore()
    robot = _Probe()
    assert _episode(robot, store, spec, failures=2, step=(0.001, -0.002, 0.0)) == py_trees.common.Status.SUCCESS
    assert _episode(robot, store, spec, failures=0, step=(0.0, 0.001, 0.0)) == py_trees.common.Status.SUCCESS
    first, second = store.updates
    assert first.X.shape == (3, 6) and second.X.shape == (1, 6)
    # three predictions at p, p+s, p+2s, success at p+3s: labels 3s, 2s, s
    np.testing.assert_allclose(first.Y, [[0.003, -0.006], [0.002, -0.004], [0.001, -0.002]], atol=1e-12)
    np.testing.assert_allclose(second.Y, [[0.0, 0.001]], atol=1e-12)
    # independent reference: the ridge solution on all samples with the model's fixed nodes and scalers
    model = store.models["p"]
    X, Y = np.vstack([X0, first.X, second.X]), np.vstack([Y0, first.Y, second.Y])
    A = model.transform(X)
    L = A.shape[1]
    targets = np.vstack([(Y - model.output_offset_) / model.output_scale_, np.zeros((L, 2))])
    reference = np.linalg.lstsq(np.vstack([A, np.sqrt(model.ridge) * np.eye(L)]), targets, rcond=None)[0]
    np.testing.assert_allclose(model.coef_, reference, atol=1e-8, rtol=0)
    assert model.n_samples_seen_ == 10


def test_a_failed_episode_learns_nothing(tmp_path):
    spec = PolicySpec("p", ("dx", "dy"), HYPER, None)
    store = PolicyStore()
    robot = _Probe()
    assert _episode(robot, store, spec, failures=20, step=(0.001, 0.0, 0.0)) == py_trees.common.Status.FAILURE
    assert store.updates == [] and not store.models["p"].is_fitted
    # without data a policy predicts no correction, then learns its first samples by a plain fit
    assert _episode(robot, store, spec, failures=1, step=(0.001, 0.0, 0.0)) == py_trees.common.Status.SUCCESS
    assert store.models["p"].is_fitted and store.models["p"].n_samples_seen_ == 2


def _updates(rng, truth, sizes) -> list:
    """PolicyUpdates of ``sizes`` samples each, labelled by ``truth`` (inputs (k, 6) -> labels (k, 2))."""
    from skilldsl.nodes.bls import PolicyUpdate

    updates = []
    for k in sizes:
        X = rng.normal(size=(k, 6))
        updates.append(PolicyUpdate("p", X, truth(X), None, None))
    return updates


def _squared(model, update) -> float:
    return float(np.sum((model.predict(update.X) - update.Y) ** 2))


@pytest.mark.parametrize("world", ["noisy successes", "changed"])
def test_predict_with_better_keeps_the_initial_model_until_the_learnt_one_predicts_the_successes_better(
        tmp_path, world):
    """Each update is scored by both models before it is learnt; the learnt model predicts from the first
    update after which its summed error is the smaller. Expected choices from models fitted here in batch:
    the initial data alone against the initial data plus the updates before each one."""
    from skilldsl.learning.bls import BroadLearningSystem

    rng = np.random.default_rng(7)
    weights = rng.normal(scale=1e-3, size=(6, 2))
    calibrated = lambda X: X @ weights                           # noqa: E731
    noise = np.random.default_rng(9)
    if world == "noisy successes":     # the initial model's function with noise twice its size: nothing to learn
        truth = lambda X: X @ weights + noise.normal(scale=5e-3, size=(len(X), 2))   # noqa: E731
    else:                              # the ring moved 4 mm: the learnt model has something to learn
        truth = lambda X: X @ weights + 0.004                                         # noqa: E731
    X0 = rng.normal(size=(12, 6))
    save_policy_data(tmp_path / "init.csv", X0, calibrated(X0), ["dx", "dy"])
    spec = PolicySpec("p", ("dx", "dy"), HYPER, tmp_path / "init.csv", predict_with="better")
    store = PolicyStore()
    store.model(spec)
    updates = _updates(rng, truth, [3, 1, 4, 2, 3, 2])
    prior = BroadLearningSystem(**dict(HYPER)).fit(X0, calibrated(X0))
    prior_error = learnt_error = 0.0
    X, Y = X0, calibrated(X0)
    probe = rng.normal(size=(1, 6))
    for update in updates:
        learnt = BroadLearningSystem(**dict(HYPER)).fit(X0, calibrated(X0))
        if len(X) > len(X0):
            learnt.partial_fit(X[len(X0):], Y[len(X0):])
        prior_error += _squared(prior, update)
        learnt_error += _squared(learnt, update)
        store.learn(spec, update)
        X, Y = np.vstack([X, update.X]), np.vstack([Y, update.Y])
        expected = store.models["p"] if learnt_error < prior_error else prior
        predicted, note = store.prediction(spec, probe[0])
        np.testing.assert_allclose(predicted, expected.predict(probe)[0], atol=1e-12)
        assert ("initial data's model" in note) == (expected is prior)
    uses_learnt = store.checks["p"].learnt_predicts()
    assert uses_learnt == (world == "changed")


def test_predict_with_learnt_predicts_with_the_learnt_model_from_the_first_update(tmp_path):
    rng = np.random.default_rng(8)
    X0 = rng.normal(size=(12, 6))
    save_policy_data(tmp_path / "init.csv", X0, X0[:, :2] * 1e-3, ["dx", "dy"])
    spec = PolicySpec("p", ("dx", "dy"), HYPER, tmp_path / "init.csv")
    store = PolicyStore()
    (update,) = _updates(rng, lambda X: X[:, :2] * 1e-3 + 0.004, [3])
    store.learn(spec, update)
    probe = rng.normal(size=(1, 6))
    predicted, note = store.prediction(spec, probe[0])
    np.testing.assert_array_equal(predicted, store.models["p"].predict(probe)[0])
    assert store.checks == {} and note == ""


def test_predict_with_better_scores_a_refusing_policy_with_its_outputs_clipped(tmp_path):
    """A policy with out_of_range "raise" refuses to predict outside its range, but learning from a success
    whose samples lie outside it must not: both models are scored with their outputs clipped."""
    from skilldsl.learning.bls import OutOfRangeError

    rng = np.random.default_rng(10)
    X0 = rng.normal(size=(12, 6))
    save_policy_data(tmp_path / "init.csv", X0, X0[:, :2] * 1e-3, ["dx", "dy"])
    spec = PolicySpec("p", ("dx", "dy"), (*HYPER, ("out_of_range", "raise")), tmp_path / "init.csv",
                      predict_with="better")
    store = PolicyStore()
    far = 50 * rng.normal(size=(3, 6))           # inputs far outside the initial data: outputs out of range
    with pytest.raises(OutOfRangeError):
        store.model(spec).predict(far)
    (update,) = _updates(rng, lambda X: X[:, :2] * 1e-3, [3])
    update.X[:] = far
    store.learn(spec, update)
    check = store.checks["p"]
    clipped = check.prior.predict(far, out_of_range="clip")
    assert check.prior_error == pytest.approx(float(np.sum((clipped - update.Y) ** 2)), rel=1e-12)
    assert check.prior_error == check.learnt_error    # the first update: the learnt model was the initial one
