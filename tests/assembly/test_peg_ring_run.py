"""A short peg-in-ring campaign through the task's tree: every trial inserts within a few attempts and the
BLS learns each success; the blind baseline's spiral covers the prior region."""

from __future__ import annotations

import numpy as np
from threadpoolctl import threadpool_limits

from skilldsl.assembly.experiment import run_peg_ring_trials, spiral_points, start_offsets, summarise
from skilldsl.nodes.bls import PolicyStore

TASK = "tasks/peg_ring.task"


def test_start_offsets_are_within_1_to_5_mm():
    offsets = start_offsets(500, seed=3)
    radius = np.linalg.norm(offsets, axis=1)
    assert radius.min() >= 0.001 and radius.max() <= 0.005
    assert abs(np.mean(radius) - 0.003) < 0.0002
    np.testing.assert_array_equal(offsets, start_offsets(500, seed=3))


def test_spiral_covers_the_prior_region_within_the_clearance():
    points = spiral_points()
    steps = np.linalg.norm(np.diff(points, axis=0), axis=1)
    assert steps.max() < 0.001
    grid = np.stack(np.meshgrid(*[np.linspace(-0.005, 0.005, 41)] * 2), -1).reshape(-1, 2)
    grid = grid[np.linalg.norm(grid, axis=1) <= 0.005]
    nearest = np.min(np.linalg.norm(grid[:, None, :] - points[None], axis=2), axis=1)
    assert nearest.max() < 0.00085           # every start within 5 mm has a spiral point inside the clearance


def test_short_campaign_inserts_within_a_bounded_number_of_attempts():
    store = PolicyStore()
    with threadpool_limits(1):
        results = run_peg_ring_trials(trials=3, seed=0, task_path=TASK, store=store, progress=False)
    assert all(r.success and r.status == "SUCCESS" for r in results)
    # early trials (a BLS with 12-20 samples) take a few attempts; the blind spiral needs 28 on average from
    # the same prior, and the task gives up after 30 (how many a trial takes varies with the machine: the
    # contacts amplify the last bits of each BLS prediction)
    assert np.mean([r.attempts for r in results]) <= 14
    # one update per trial, with one relabelled sample per prediction (= attempt)
    assert [len(u.X) for u in store.updates] == [r.attempts for r in results if r.attempts]
    for update in store.updates:
        # labels lead from each recorded insertion point to the success point p*
        target = np.tile(update.success_point[:2], (len(update.Y), 1))
        np.testing.assert_allclose(update.points[:, :2] + update.Y, target)
    assert summarise(results)["success_rate"] == 1.0
