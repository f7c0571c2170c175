"""The bounded search of tasks/peg_ring.task in the cell, with a ring 5 mm off the estimate and a BLS that would
walk away: every estimate stays within the task's region, the divergence is caught, and the fallback's spiral
inserts within the attempt budget; what a trial that succeeded only after the fallback learns."""

from __future__ import annotations

import numpy as np
from threadpoolctl import threadpool_limits

import skilldsl
from skilldsl.assembly.geometry import RING_XY
from skilldsl.assembly.trial import run_tree_trial
from skilldsl.compiler.tree import compile_task
from skilldsl.learning.bls import BroadLearningSystem
from skilldsl.nodes.bls import BLSPredict, PolicyStore, load_policy_data
from skilldsl.shipped import TASKS

RING_OFF = 0.005                 # the prior's bound: the ring 5 mm from the estimate
COMPLIANCE = 0.0005              # how far a contact pushes the peg from where the arm was sent [m]


class RecordingStore(PolicyStore):
    """A policy store that keeps every correction its BLS predicted."""

    def __init__(self):
        super().__init__()
        self.predictions: list[np.ndarray] = []

    def prediction(self, spec, x):
        y, note = super().prediction(spec, x)
        self.predictions.append(y)
        return y, note


def bounded_trial(label_map, angle: float, seed: int = 3):
    """One trial of the task from an estimate 5 mm off the ring towards ``angle``, its BLS fitted on the task's
    initial data set with the labels mapped by ``label_map``: (task parameters, store, trial)."""
    estimate = np.asarray(RING_XY) + RING_OFF * np.array([np.cos(angle), np.sin(angle)])
    compiled = compile_task(skilldsl.load_task(TASKS / "peg_ring.task"),
                            params={"estimate": np.array([*estimate, 0.0])})
    spec = next(node.spec for node in compiled.root.iterate() if isinstance(node, BLSPredict))
    X, Y = load_policy_data(spec.data, list(spec.outputs))
    store = RecordingStore()
    store.models[spec.name] = BroadLearningSystem(**dict(spec.hyperparameters)).fit(X, label_map(Y))
    with threadpool_limits(1):
        trial = run_tree_trial(compiled, estimate, seed, store)
    return compiled.params, store, trial


def check_bounded(params: dict, trial, angle: float) -> None:
    """Every estimate within the region, every contact where its estimate sent the peg, the budget respected."""
    region = params["region"]
    estimates = np.asarray(trial.estimates)
    assert len(estimates) == len(trial.points) and np.allclose(estimates[0], 0.0, atol=1e-12)
    assert np.linalg.norm(estimates, axis=1).max() <= region + 1e-12
    # the peg, measured (scoring), relative to the estimate: at each contact where the search sent it
    start = RING_OFF * np.array([np.cos(angle), np.sin(angle)])
    contacts = np.asarray(trial.points)[:-1] - start
    assert np.linalg.norm(contacts - estimates[:-1], axis=1).max() < COMPLIANCE
    assert len(trial.points) - 1 <= params["max_attempts"]
    assert (trial.status == "SUCCESS" and trial.inserted) or trial.status == "FAILURE"


def test_a_bls_asking_for_corrections_ten_times_too_long_stays_in_the_region():
    angle = 4.0
    params, store, trial = bounded_trial(lambda Y: 10 * Y, angle)
    asked = np.linalg.norm(np.asarray(store.predictions), axis=1).max()
    assert asked > 2 * params["region"]          # unbounded, such a correction leaves the region from anywhere in it
    check_bounded(params, trial, angle)
    assert any(trial.fallback)                   # a correction longer than max_step: the search fell back
    assert trial.inserted and trial.status == "SUCCESS"


def test_a_sign_flipped_bls_is_caught_and_the_fallback_inserts_and_learns_every_contact():
    params, store, trial = bounded_trial(lambda Y: -Y, 2.0)
    check_bounded(params, trial, 2.0)
    assert trial.inserted and trial.status == "SUCCESS" and any(trial.fallback)
    k = trial.fallback.index(True)
    assert 1 <= k <= params["patience"] + 1      # caught after at most `patience` contacts no deeper than the best
    # the trial succeeded only after the fallback: every contact of it, the BLS's and the spiral's, is learnt,
    # labelled with the offset from its insertion point to the success point
    [update] = store.updates
    attempts = len(trial.points) - 1
    assert len(update.X) == attempts == len(store.predictions)
    np.testing.assert_allclose(update.points[:, :2] + update.Y, np.tile(update.success_point[:2], (attempts, 1)))
