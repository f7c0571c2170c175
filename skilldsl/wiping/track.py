"""Off-track detection: how far the tool is from the planned wiping path, and whether contact was lost.

A :class:`Track` is the planned in-plane path of the pad (positions (N, 3) at times (N,)). The tool is off
track when the pad's horizontal distance to the nearest point of the path exceeds ``tolerance`` [m]; contact
is lost when the normal force stays below ``contact_fraction`` of the setpoint for ``contact_timeout`` [s]
after contact was made (:class:`ContactWatch`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Track:
    """Planned pad positions ``points`` (N, 3) [m] at ``times`` (N,) [s] from the start of the row."""

    times: np.ndarray
    points: np.ndarray

    def nearest(self, position: np.ndarray) -> tuple[int, float]:
        """(index of the nearest path point, horizontal distance [m]) to ``position``."""
        gaps = np.linalg.norm(self.points[:, :2] - np.asarray(position)[:2], axis=1)
        k = int(np.argmin(gaps))
        return k, self._segment_distance(k, np.asarray(position)[:2], float(gaps[k]))

    def _segment_distance(self, k: int, xy: np.ndarray, best: float) -> float:
        for a, b in ((k - 1, k), (k, k + 1)):
            if a < 0 or b >= len(self.points):
                continue
            pa, pb = self.points[a, :2], self.points[b, :2]
            span = pb - pa
            length2 = float(span @ span)
            if length2 > 0:
                s = np.clip((xy - pa) @ span / length2, 0.0, 1.0)
                best = min(best, float(np.linalg.norm(pa + s * span - xy)))
        return best

    def deviation(self, position: np.ndarray) -> float:
        """Horizontal distance [m] from ``position`` to the path."""
        return self.nearest(position)[1]


@dataclass
class ContactWatch:
    """Tracks contact: made once the force exceeds ``make_fraction`` of the setpoint; lost when it stays
    below ``lose_fraction`` for ``timeout`` [s]."""

    setpoint: float
    make_fraction: float = 0.6
    lose_fraction: float = 0.25
    timeout: float = 0.25
    made: bool = False
    _low_since: float | None = None

    def update(self, normal_force: float, time: float) -> bool:
        """Feed a reading at ``time`` [s]; True when contact, once made, is now lost."""
        if not self.made:
            self.made = normal_force >= self.make_fraction * self.setpoint
            return False
        if normal_force >= self.lose_fraction * self.setpoint:
            self._low_since = None
            return False
        if self._low_since is None:
            self._low_since = time
        return time - self._low_since >= self.timeout
