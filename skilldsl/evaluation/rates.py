"""Rates with their intervals, and whether two campaigns' rates differ beyond what their samples allow.

A campaign's claims are rates: k successes in n episodes. On another machine the episodes' last bits differ
and a borderline episode may go the other way, so a rate holds only within its sampling interval. Every
rate in a report carries its 95% Wilson score interval (scipy's ``binomtest(...).proportion_ci``), and
:func:`compare` decides, cell by cell, whether a new campaign's rate differs from a published one beyond
noise: a two-sided Fisher exact test of the two samples, with Holm's correction over the cells compared
(so that a table of forty cells does not differ somewhere by chance alone).

>>> Rate("random/pour_drink/dmp/TSR", 49, 50).text()
'49/50 (98%, 89-100%)'
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

#: confidence of every interval, and family-wise level of :func:`compare`
CONFIDENCE = 0.95


def wilson(successes: int, trials: int, confidence: float = CONFIDENCE) -> tuple[float, float]:
    """The Wilson score interval of ``successes`` in ``trials`` (``(0, 1)`` without trials)."""
    if trials == 0:
        return 0.0, 1.0
    from scipy.stats import binomtest

    interval = binomtest(successes, trials).proportion_ci(confidence, method="wilson")
    return float(interval.low), float(interval.high)


@dataclass(frozen=True)
class Rate:
    """``successes`` out of ``trials`` in the cell named ``cell`` (slash-separated, e.g. ``pick/dmp``)."""

    cell: str
    successes: int
    trials: int

    @property
    def value(self) -> float | None:
        return self.successes / self.trials if self.trials else None

    def interval(self) -> tuple[float, float]:
        return wilson(self.successes, self.trials)

    def text(self) -> str:
        """``k/n (p%, lo-hi%)`` with the 95% Wilson interval, or ``-`` without trials."""
        return fraction(self.successes, self.trials)

    def to_dict(self) -> dict:
        low, high = self.interval()
        return {**asdict(self), "rate": self.value, "interval": [round(low, 4), round(high, 4)]}

    @classmethod
    def from_dict(cls, data: dict) -> Rate:
        return cls(str(data["cell"]), int(data["successes"]), int(data["trials"]))


def fraction(successes: int, trials: int) -> str:
    """``k/n (p%, lo-hi%)``: the rate and its 95% Wilson interval, or ``-`` when there were no trials."""
    if not trials:
        return "-"
    low, high = wilson(successes, trials)   # rounded outwards: the interval shown contains the exact one
    return (f"{successes}/{trials} ({100.0 * successes / trials:.0f}%, {math.floor(100 * low + 1e-9)}-"
            f"{math.ceil(100 * high - 1e-9)}%)")


@dataclass(frozen=True)
class Comparison:
    """A cell's published and new rate, the Fisher exact test's p-value, and the verdict after Holm's
    correction over every compared cell."""

    cell: str
    published: Rate | None
    new: Rate | None
    p_value: float | None = None
    differs: bool = False

    def to_dict(self) -> dict:
        return {"cell": self.cell, "published": self.published and self.published.to_dict(),
                "new": self.new and self.new.to_dict(), "p_value": self.p_value, "differs": self.differs}


def compare(published: list[Rate], new: list[Rate], level: float = 1 - CONFIDENCE) -> list[Comparison]:
    """Each cell of either list, in the published order (new cells last): its two rates and whether they
    differ beyond noise (Fisher exact, two-sided, Holm-corrected at ``level`` over the cells both have)."""
    from scipy.stats import fisher_exact

    old = {rate.cell: rate for rate in published}
    fresh = {rate.cell: rate for rate in new}
    cells = list(old) + [cell for cell in fresh if cell not in old]
    p_values = {}
    for cell in cells:
        a, b = old.get(cell), fresh.get(cell)
        if a and b and a.trials and b.trials:
            table = [[a.successes, a.trials - a.successes], [b.successes, b.trials - b.successes]]
            p_values[cell] = float(fisher_exact(table).pvalue)
    rejected = holm(p_values, level)
    return [Comparison(cell, old.get(cell), fresh.get(cell), p_values.get(cell), cell in rejected)
            for cell in cells]


def holm(p_values: dict[str, float], level: float) -> set[str]:
    """The keys whose hypotheses Holm's step-down procedure rejects at family-wise ``level``."""
    ordered = sorted(p_values.items(), key=lambda item: item[1])
    rejected = set()
    for rank, (key, p_value) in enumerate(ordered):
        if p_value > level / (len(ordered) - rank):
            break
        rejected.add(key)
    return rejected
