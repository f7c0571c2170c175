"""Confidence intervals of campaign means against independent references: scipy's t interval, and the
bootstrap's coverage of a known mean."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import stats

from skilldsl.evaluation.intervals import bootstrap_mean, t_interval


def test_t_interval_is_scipys():
    values = [1.62, 1.41, 1.93, 1.55, 1.74, 2.05]
    figures = t_interval(values)
    reference = stats.t.interval(0.95, len(values) - 1, loc=np.mean(values), scale=stats.sem(values))
    assert (figures["low"], figures["high"]) == pytest.approx(reference, rel=1e-12)
    assert figures["std"] == pytest.approx(np.std(values, ddof=1))
    assert (figures["n"], figures["min"], figures["max"]) == (6, 1.41, 2.05)
    single = t_interval([1.5])
    assert single["mean"] == 1.5 and single["low"] == -np.inf and single["high"] == np.inf


def test_the_bootstrap_interval_is_reproducible_and_covers_the_mean_as_often_as_it_says():
    values = np.random.default_rng(1).exponential(2.0, 60)
    assert bootstrap_mean(values) == bootstrap_mean(values)
    low, high = bootstrap_mean(values)
    assert low < values.mean() < high
    rng = np.random.default_rng(2)
    samples = [rng.exponential(2.0, 60) for _ in range(200)]
    covered = [lo <= 2.0 <= hi for lo, hi in (bootstrap_mean(x, resamples=400, seed=i) for i, x in enumerate(samples))]
    assert 0.88 <= np.mean(covered) <= 0.99       # nominal 95% (percentile intervals run a little short)
