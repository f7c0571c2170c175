"""Broad Learning System nodes: ``predict`` writes a policy's outputs to the blackboard, ``learn`` updates it.

A task declares a policy (inputs are expressions, outputs blackboard variables, BLS hyperparameters and an
optional initial data set)::

    policy ring {
        inputs: [force(), torque()]
        outputs: [dx, dy]
        hyperparameters: { n_feature_groups: 4, nodes_per_group: 8, n_enhancement: 40, ridge: 1e-2 }
        data: "peg_ring_init.csv"
    }

:class:`BLSPredict` (``predict ring``) evaluates the inputs against the run's environment (the wrist wrench,
the TCP, the blackboard...), concatenates them into one row x, predicts y = BLS(x) and writes each output
variable; it answers SUCCESS at once. :class:`BLSLearnOnSuccess` (``learn ring(relabel = success_offset,
point = tcp().position) { ... }``) decorates a subtree: every ``predict`` of the same policy inside it records
(x, y, point_i); when the subtree succeeds the n recorded samples are relabelled and learnt incrementally
(:meth:`~skilldsl.learning.bls.BroadLearningSystem.partial_fit`, paper eqs. 17-20); when it fails they are
dropped. Relabelling ``success_offset`` is the paper's rule for the peg-in-ring task: the success point p* is
taken as the true target, so sample i is labelled ``p* - point_i`` (first n_outputs components).

Models live in a :class:`PolicyStore` shared through ``RunContext.services["bls"]`` so that one policy keeps
learning across runs (pass the same store to every run's context); a run without one creates its own from
the declarations. A policy with no data yet predicts zeros (no correction) until its first success.

The nodes are compiled by :mod:`skilldsl.compiler.policy`.
"""

from __future__ import annotations

import copy
import csv
import io
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import py_trees

from skilldsl.errors import UserError
from skilldsl.files.inputs import problem, read_text_file
from skilldsl.files.limits import MAX_CSV_BYTES
from skilldsl.files.outputs import write_atomic
from skilldsl.learning.bls import BroadLearningSystem, OutOfRangeError
from skilldsl.nodes.base import Leaf
from skilldsl.nodes.context import BlackboardKeyMissing, MarkerNotVisible, RunContext, Value

Status = py_trees.common.Status
SERVICE = "bls"


# ------------------------------------------------------------------------------------------------ data


def relabel_success_offsets(points: np.ndarray, success_point: np.ndarray, n_outputs: int) -> np.ndarray:
    """Labels of the paper's relabelling: row i is ``success_point - points[i]`` in its first ``n_outputs``
    components (the offset that would have led from the i-th insertion point straight to the success)."""
    points = np.atleast_2d(np.asarray(points, dtype=float))
    success_point = np.asarray(success_point, dtype=float).ravel()
    if points.shape[1] < n_outputs or success_point.size < n_outputs:
        raise ValueError(f"points need at least {n_outputs} components to label {n_outputs} outputs")
    return success_point[None, :n_outputs] - points[:, :n_outputs]


def save_policy_data(path: str | Path, X: np.ndarray, Y: np.ndarray, outputs: list[str]) -> None:
    """Write a policy data set: a CSV with columns ``x0..x{d-1}`` (inputs) then the output names."""
    X, Y = np.atleast_2d(X), np.atleast_2d(Y)
    header = [f"x{i}" for i in range(X.shape[1])] + list(outputs)
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    text = io.StringIO(newline="")
    writer = csv.writer(text)
    writer.writerow(header)
    writer.writerows(np.hstack([X, Y]).tolist())
    write_atomic(path, text.getvalue())   # a reader (or a crash) never sees half a data set


def load_policy_data(path: str | Path, outputs: list[str]) -> tuple[np.ndarray, np.ndarray]:
    """Read a policy data set written by :func:`save_policy_data`: (X (N, d), Y (N, len(outputs))).

    The output columns are found by name; every other column is an input, in file order.
    """
    path = Path(path)
    try:
        rows = list(csv.reader(read_text_file(path, MAX_CSV_BYTES).splitlines()))
    except OSError as error:
        raise UserError(problem(error, "policy data file"), str(path)) from None
    except UnicodeDecodeError as error:
        raise UserError(f"policy data is not UTF-8 text ({error.reason} at byte {error.start})", str(path)) from None
    if len(rows) < 2:
        raise UserError("policy data needs a header and at least one row", str(path))
    header = [name.strip() for name in rows[0]]
    missing = [name for name in outputs if name not in header]
    if missing:
        raise UserError(f"policy data has no column(s) {', '.join(missing)} (header: {', '.join(header)})",
                        str(path), 1)
    try:
        values = np.array([[float(v) for v in row] for row in rows[1:]], dtype=float)
    except ValueError as error:
        raise UserError(f"policy data: {error}", str(path)) from None
    out = [header.index(name) for name in outputs]
    inputs = [i for i in range(len(header)) if i not in out]
    return values[:, inputs], values[:, out]


# ------------------------------------------------------------------------------------------------ models


@dataclass(frozen=True)
class PolicySpec:
    """What a node needs to find or create its policy's model: name, outputs, BLS hyperparameters, the
    initial data set file (absolute path or None), and which model predicts (``"learnt"`` or ``"better"``,
    :class:`PriorCheck`)."""

    name: str
    outputs: tuple[str, ...]
    hyperparameters: tuple[tuple[str, Any], ...] = ()
    data: Path | None = None
    predict_with: str = "learnt"


@dataclass
class PolicyUpdate:
    """One learning step: the samples learnt (inputs X, labels Y, the points they were predicted at) and the
    success point p*."""

    policy: str
    X: np.ndarray
    Y: np.ndarray
    points: np.ndarray | None
    success_point: np.ndarray | None


@dataclass
class PriorCheck:
    """``predict_with: better``: the model of the policy's initial data alone (None: it has none, and predicts
    zeros) kept beside the learnt one, and the squared error of each on the samples of every success, each
    update scored before the learnt model learns it (a prequential score: what each would have predicted).
    The learnt model predicts once its error is the smaller; until then the initial one does. A first update
    cannot tell them apart (the learnt model is still the initial one then), so the initial model predicts
    at least until the second success."""

    prior: BroadLearningSystem | None
    prior_error: float = 0.0
    learnt_error: float = 0.0

    def score(self, learnt: BroadLearningSystem, update: PolicyUpdate) -> None:
        self.prior_error += _squared_error(self.prior, update)
        self.learnt_error += _squared_error(learnt, update)

    def learnt_predicts(self) -> bool:
        return self.learnt_error < self.prior_error

    def describe(self) -> str:
        return (f"the initial data's model: its squared error on the successes so far {self.prior_error:.3g}, "
                f"the learnt one's {self.learnt_error:.3g}")


def _squared_error(model: BroadLearningSystem | None, update: PolicyUpdate) -> float:
    """Sum of squared differences between ``model``'s bounded predictions of ``update``'s inputs and its
    labels (a model that refuses outputs out of range scores them clipped); a model that is None or not fitted
    predicts zeros."""
    if model is None or not model.is_fitted:
        predicted = np.zeros_like(update.Y)
    else:
        mode = "clip" if model.out_of_range == "raise" else None
        predicted = model.predict(update.X, out_of_range=mode).reshape(len(update.X), -1)
    return float(np.sum((predicted - update.Y) ** 2))


@dataclass
class PolicyStore:
    """The BLS models of a run (or of many runs: share one store), by policy name, and their updates."""

    models: dict[str, BroadLearningSystem] = field(default_factory=dict)
    updates: list[PolicyUpdate] = field(default_factory=list)
    #: per policy with ``predict_with: better``: its initial model and the two models' scores
    checks: dict[str, PriorCheck] = field(default_factory=dict)

    def model(self, spec: PolicySpec) -> BroadLearningSystem:
        """The learnt model of ``spec`` (created on first use, and fitted on its initial data set if it has
        one)."""
        if spec.name not in self.models:
            model = BroadLearningSystem(**dict(spec.hyperparameters))
            if spec.data is not None:
                X, Y = load_policy_data(spec.data, list(spec.outputs))
                model.fit(X, Y)
            self.models[spec.name] = model
            if spec.predict_with == "better":
                self.checks[spec.name] = PriorCheck(copy.deepcopy(model) if model.is_fitted else None)
        return self.models[spec.name]

    def predicting(self, spec: PolicySpec) -> tuple[BroadLearningSystem | None, str]:
        """The model that predicts for ``spec`` now (None: zeros), and why, in words ("" for the learnt one)."""
        learnt = self.model(spec)
        check = self.checks.get(spec.name)
        if check is None or check.learnt_predicts():
            return learnt, ""
        return check.prior, check.describe()

    def predict(self, spec: PolicySpec, x: np.ndarray) -> np.ndarray:
        """Outputs (n_outputs,) for one input row; zeros while the model has no data. The model's
        ``out_of_range`` applies: an output outside its training range is clipped, or raises
        :class:`~skilldsl.learning.bls.OutOfRangeError`."""
        return self.prediction(spec, x)[0]

    def prediction(self, spec: PolicySpec, x: np.ndarray) -> tuple[np.ndarray, str]:
        """:meth:`predict` and what it did, in words: which model predicted when it is not the learnt one, what
        ``out_of_range`` did ("" when neither applies)."""
        model, which = self.predicting(spec)
        if model is None or not model.is_fitted:
            return np.zeros(len(spec.outputs)), which
        raw = model.predict(np.atleast_2d(x), out_of_range="allow").reshape(1, -1)
        y = model.bound(raw).reshape(-1)
        clipped = [f"{name} from {r:.4g}" for name, r, v in zip(spec.outputs, raw[0], y, strict=True) if r != v]
        notes = [which] + ([f"clipped to the training range: {', '.join(clipped)}"] if clipped else [])
        return y, "; ".join(note for note in notes if note)

    def learn(self, spec: PolicySpec, update: PolicyUpdate) -> None:
        """Learn ``update``'s samples: incrementally (eqs. 17-20), or a first fit for a model with no data;
        with ``predict_with: better`` both models are scored on them first (:class:`PriorCheck`)."""
        model = self.model(spec)
        if spec.name in self.checks:
            self.checks[spec.name].score(model, update)
        if model.is_fitted:
            model.partial_fit(update.X, update.Y)
        else:
            model.fit(update.X, update.Y)
        self.updates.append(update)


def _store(context: RunContext) -> PolicyStore:
    return context.services.setdefault(SERVICE, PolicyStore())


def _row(values: list[Any]) -> np.ndarray:
    """Concatenate evaluated inputs (numbers and vectors) into one row."""
    parts = [np.atleast_1d(np.asarray(v, dtype=float)).ravel() for v in values]
    return np.concatenate(parts) if parts else np.zeros(0)


# ------------------------------------------------------------------------------------------------ nodes


class BLSPredict(Leaf):
    """``predict <policy>``: evaluate the inputs, predict, write each output to the blackboard; SUCCESS.

    FAILURE (with the reason) when an input cannot be evaluated (a marker not seen, a blackboard variable not
    set), or when the policy's ``out_of_range: "raise"`` refuses an output outside its training range; with
    ``"clip"`` the clipped outputs are written and the feedback (in the trace) says which. Every enclosing
    :class:`BLSLearnOnSuccess` of the same policy records the sample.
    """

    def __init__(self, name: str, spec: PolicySpec, inputs: list[Value], source: str | None = None):
        super().__init__(name, source)
        self.spec = spec
        self.inputs = list(inputs)
        #: the blackboard keys the outputs go to (its subtree instance's scope); empty: the outputs' names
        self.keys: tuple[str, ...] = ()
        self.recorders: list[BLSLearnOnSuccess] = []
        self.last_input: np.ndarray | None = None
        self.last_output: np.ndarray | None = None

    def setup(self, **kwargs: Any) -> None:
        super().setup(**kwargs)
        self.store = _store(self.context)
        self.store.model(self.spec)  # reads and fits the initial data now, so a bad file shows before motion

    def update(self) -> Status:
        env = self.context.environment()
        try:
            x = _row([value(env) for value in self.inputs])
        except (MarkerNotVisible, BlackboardKeyMissing) as missing:
            return self.fail(str(missing))
        try:
            y, note = self.store.prediction(self.spec, x)
        except OutOfRangeError as refused:
            return self.fail(f"refused: {refused}")
        for key, value in zip(self.keys or self.spec.outputs, y, strict=True):
            self.context.write(key, float(value), writer=self.name)
        for recorder in self.recorders:
            recorder.record(x, y, env)
        self.last_input, self.last_output = x, y
        values = ", ".join(f"{k} = {v:.4g}" for k, v in zip(self.spec.outputs, y, strict=True))
        self.feedback_message = f"{values} ({note})" if note else values
        return Status.SUCCESS


class BLSLearnOnSuccess(py_trees.decorators.Decorator):
    """``learn <policy>(relabel = ..., point = ...) { child }``: learn the child's predictions on success.

    ``relabel`` is ``"success_offset"`` (label_i = point* - point_i, ``point`` evaluated at each prediction
    and at the success) or ``"none"`` (label_i = the output variables' values on the blackboard at success).
    The decorator's status is its child's.
    """

    def __init__(self, name: str, child: py_trees.behaviour.Behaviour, spec: PolicySpec,
                 relabel: str = "none", point: Value | None = None):
        super().__init__(name=name, child=child)
        if relabel not in ("none", "success_offset"):
            raise ValueError(f"unknown relabel mode {relabel!r}")
        if relabel == "success_offset" and point is None:
            raise ValueError("relabel = success_offset needs a point")
        self.spec, self.relabel, self.point = spec, relabel, point
        self.keys: tuple[str, ...] = ()  # as BLSPredict's
        self.context: RunContext | None = None
        self.samples: list[tuple[np.ndarray, np.ndarray, np.ndarray | None]] = []

    def setup(self, **kwargs: Any) -> None:
        self.context = kwargs.get("context")
        if not isinstance(self.context, RunContext):
            raise RuntimeError(f"learn '{self.name}' needs setup(context=RunContext(...))")
        self.store = _store(self.context)

    def initialise(self) -> None:
        self.samples = []
        self.feedback_message = ""

    def record(self, x: np.ndarray, y: np.ndarray, env) -> None:
        """Called by a :class:`BLSPredict` inside: remember (x, y, point now)."""
        point = None if self.point is None else np.asarray(self.point(env), dtype=float).ravel()
        self.samples.append((np.asarray(x, dtype=float), np.asarray(y, dtype=float), point))

    def update(self) -> Status:
        status = self.decorated.status
        if status == Status.SUCCESS:
            self._learn()
        elif status == Status.FAILURE:
            self.feedback_message = f"failed: {len(self.samples)} sample(s) dropped"
            self.samples = []
        return status

    def _learn(self) -> None:
        if not self.samples:
            self.feedback_message = "succeeded with no prediction to learn"
            return
        env = self.context.environment()
        X = np.vstack([s[0] for s in self.samples])
        n_out = len(self.spec.outputs)
        points = success = None
        if self.relabel == "success_offset":
            points = np.vstack([s[2] for s in self.samples])
            success = np.asarray(self.point(env), dtype=float).ravel()
            Y = relabel_success_offsets(points, success, n_out)
        else:
            keys = self.keys or self.spec.outputs
            Y = np.tile([float(self.context.read(k)) for k in keys], (len(self.samples), 1))
        self.store.learn(self.spec, PolicyUpdate(self.spec.name, X, Y, points, success))
        self.feedback_message = f"learnt {len(self.samples)} sample(s)"
        self.samples = []
