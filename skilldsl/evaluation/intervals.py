"""Confidence intervals of campaign figures: Wilson for rates, Student's t and the bootstrap for means.

A rate ``k/n`` (inserted trials, successful episodes) gets the Wilson score interval, which stays inside [0, 1]
and is not degenerate at 0/n or n/n (the normal approximation is). A mean of independent values (one figure per
base seed) gets Student's t interval; a mean of values that are not a sample of independent runs of their own
(the trials of one learning run) gets the percentile bootstrap, with its resampling seeded so a report is
reproducible.

>>> low, high = wilson(98, 100)
>>> round(low, 3), round(high, 3)
(0.93, 0.994)
>>> round(t_interval([1.6, 1.4, 1.9, 1.5, 1.7])["mean"], 6)
1.62
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from scipy import stats

CONFIDENCE = 0.95


def wilson(successes: int, trials: int, confidence: float = CONFIDENCE) -> tuple[float, float]:
    """The Wilson score interval (low, high) of the rate ``successes / trials``; (0, 1) when there are none."""
    if trials <= 0:
        return 0.0, 1.0
    if not 0 <= successes <= trials:
        raise ValueError(f"{successes} successes out of {trials} trials")
    z = stats.norm.ppf(0.5 + confidence / 2)
    p = successes / trials
    centre = (p + z * z / (2 * trials)) / (1 + z * z / trials)
    half = z / (1 + z * z / trials) * np.sqrt(p * (1 - p) / trials + z * z / (4 * trials * trials))
    return float(max(0.0, centre - half)), float(min(1.0, centre + half))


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
