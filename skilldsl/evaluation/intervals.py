"""Confidence intervals of the means a campaign reports (its rates' are :mod:`skilldsl.evaluation.rates`').

A mean of independent values (one figure per base seed) gets Student's t interval; a mean of values that are not
a sample of independent runs of their own (the trials of one learning run, which feed each other) gets the
percentile bootstrap, with its resampling seeded so that a report is reproducible.

>>> figures = t_interval([1.6, 1.4, 1.9, 1.5, 1.7])
>>> round(figures["mean"], 6), round(figures["low"], 3), round(figures["high"], 3)
(1.62, 1.381, 1.859)
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from scipy import stats

from skilldsl.evaluation.rates import CONFIDENCE


def t_interval(values: Sequence[float], confidence: float = CONFIDENCE) -> dict:
    """Mean, sample standard deviation, min, max and the t interval (low, high) of the mean of ``values``
    (independent figures, e.g. one per base seed). With one value the interval is that value's, unbounded."""
    x = np.asarray(values, dtype=float)
    if x.size == 0:
        raise ValueError("no values")
    mean = float(x.mean())
    if x.size == 1:
        return {"n": 1, "mean": mean, "std": float("nan"), "min": mean, "max": mean,
                "low": float("-inf"), "high": float("inf")}
    std = float(x.std(ddof=1))
    half = float(stats.t.ppf(0.5 + confidence / 2, x.size - 1) * std / np.sqrt(x.size))
    return {"n": int(x.size), "mean": mean, "std": std, "min": float(x.min()), "max": float(x.max()),
            "low": mean - half, "high": mean + half}


def bootstrap_mean(values: Sequence[float], confidence: float = CONFIDENCE, resamples: int = 2000,
                   seed: int = 0) -> tuple[float, float]:
    """The percentile bootstrap interval (low, high) of the mean of ``values`` (``resamples`` resamples drawn
    from ``numpy.random.default_rng(seed)``)."""
    x = np.asarray(values, dtype=float)
    if x.size == 0:
        raise ValueError("no values")
    means = np.random.default_rng(seed).choice(x, size=(resamples, x.size), replace=True).mean(axis=1)
    tail = 100 * (1 - confidence) / 2
    return float(np.percentile(means, tail)), float(np.percentile(means, 100 - tail))
