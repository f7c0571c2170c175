"""The robot's clock of a real arm, and of its dry run.

The runtime ticks the tree and calls ``robot.advance(period)``; the robot's time is the sum of those periods
(exact, as :func:`tests.robot_contract.check_robot_contract` asks). A real arm moves in wall time, so
:class:`WallClock` sleeps in ``advance`` until wall time has caught up with robot time: the servo stream then
leaves at the control rate. When the caller falls behind (a long perception or a first-use training between
two ticks), robot time does not jump ahead to catch up: the clock re-anchors, the motion continues from
where it stood (the arm held the last target meanwhile) and the stall is counted. So robot time is wall time
minus the stalls, and a timeout in a task file never fires because of a slow tick. :class:`SimulatedClock`
never sleeps (the dry run): it lets the simulated controller's time pass instead.
"""

from __future__ import annotations

import time
from collections.abc import Callable


class WallClock:
    """Robot time that follows wall time, sleeping in :meth:`advance` (see the module docstring)."""

    def __init__(self, max_lag_s: float = 0.05, now: Callable[[], float] = time.monotonic,
                 sleep: Callable[[float], None] = time.sleep) -> None:
        self.max_lag_s = float(max_lag_s)
        self._now, self._sleep = now, sleep
        self.time = 0.0
        self._origin = now()
        self.stalls = 0
        self.stalled_s = 0.0

    def advance(self, seconds: float) -> None:
        self.time += seconds
        late = self._now() - (self._origin + self.time)
        if late > self.max_lag_s:
            self.stalls += 1
            self.stalled_s += late
            self._origin += late
        elif late < 0:
            self._sleep(-late)


class SimulatedClock:
    """Robot time of a dry run: ``advance`` calls ``step(seconds)`` (the simulated controller's) at once."""

    def __init__(self, step: Callable[[float], None]) -> None:
        self._step = step
        self.time = 0.0
        self.stalls = 0
        self.stalled_s = 0.0

    def advance(self, seconds: float) -> None:
        self.time += seconds
        self._step(seconds)
