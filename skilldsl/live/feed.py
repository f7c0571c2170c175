"""What the live page of one run shows, gathered in the loop's thread and read by the server's.

:class:`RunFeed` hooks the run as a recorder does (:meth:`RunFeed.attach` returns the runtime's per-tick
monitor) plus the runtime's event stream (:meth:`RunFeed.on_event`, every trace event as it is made) and the
controller's state (:meth:`RunFeed.on_control`). It keeps the run so far in the replay page's shape
(:func:`skilldsl.replay.page.replay_data`): the events, the robot's time series, the wrist images with the
tags found, the overview camera's stills. The loop's thread only appends to lists (atomic under the GIL); the
server's thread reads them up to lengths it took first, so neither waits for the other.

Watched and unwatched runs cost differently on purpose. With nobody connected (:attr:`RunFeed.watchers` 0)
the state is sampled at :data:`IDLE_SERIES_HZ` and the overview camera is not rendered (a still costs about a
tenth of a second of TinyRenderer): a run with ``--live`` that nobody watches costs what a plain run does
(benchmarks/bench_live.py). Once someone watches, samples come at :data:`SERIES_HZ` of robot time and an
overview still every :data:`OVERVIEW_PERIOD` of wall time. Nothing here commands the robot or draws from its
random generators (the F/T sensor is read without noise, the camera films a mirror), so a live run that
nobody pauses is the run without ``--live``.
"""

from __future__ import annotations

import time as wall
from collections.abc import Callable
from pathlib import Path
from typing import Any

import cv2

from skilldsl.replay.page import WRIST_WIDTH, jpeg_data_uri, outcome_text, replay_data
from skilldsl.replay.recorder import is_simulated
from skilldsl.replay.series import COLUMNS, RobotSeries
from skilldsl.replay.trace import Trace
from skilldsl.robot.base import Robot
from skilldsl.runtime.trace import strict_json

#: state samples per second of robot time while someone watches, and while nobody does
SERIES_HZ = 25.0
IDLE_SERIES_HZ = 2.0
#: wall seconds between overview stills while someone watches
OVERVIEW_PERIOD = 0.5
#: the overview stills kept for the replay the page turns into (every other one is dropped beyond)
MAX_OVERVIEW = 400
#: wall seconds between two wake-ups of the server while the run ticks (a tick is ~1 ms: batch them)
WAKE_PERIOD = 0.05


class RunFeed:
    """The live state of one run (see the module doc). ``on_change()`` is set by the server: called from the
    loop's thread when there is something new and someone watches."""

    def __init__(self) -> None:
        self.events: list[dict[str, Any]] = []
        self.series = RobotSeries()
        self.wrist: list[dict[str, Any]] = []
        self.overview: list[dict[str, Any]] = []
        self.control: dict[str, Any] = {}
        self.control_version = 0
        self.ended = False
        self.watchers = 0
        self.on_change: Callable[[], None] | None = None
        self.robot: Robot | None = None
        self._mirror: Callable[[], Robot] | None = None
        self._camera = None
        self._start = 0.0
        self._next_sample = 0.0
        self._last_still = self._last_wake = -float("inf")

    # -- the loop's thread -------------------------------------------------------------------------------------
    def attach(self, robot: Robot, mirror: Callable[[], Robot] | None = None):
        """Start watching ``robot``; returns the monitor for :func:`skilldsl.runtime.loop.run` (``mirror``: as
        for :meth:`skilldsl.replay.RunRecorder.attach`, the copy of a cell of its own the overview films)."""
        self.robot, self._mirror, self._start = robot, mirror, robot.time
        if hasattr(robot, "add_observation_callback") and hasattr(robot, "scene"):
            from skilldsl.perception.aruco import MarkerDetector

            detector = MarkerDetector(marker_sizes=robot.scene.marker_sizes())
            robot.add_observation_callback(lambda frames, markers: self._wrist_image(frames, markers, detector))
        return self.monitor

    def monitor(self, t: float) -> None:
        """After a tick at run time ``t`` [s]: a state sample when due, an overview still when watched."""
        if t + 1e-9 >= self._next_sample:
            self.series.sample(self.robot, t)
            self._next_sample = t + 1.0 / (SERIES_HZ if self.watchers else IDLE_SERIES_HZ)
        if self.watchers:
            now = wall.monotonic()
            if now - self._last_still >= OVERVIEW_PERIOD and is_simulated(self.robot):
                self._last_still = now
                self._overview_still(t)
            if now - self._last_wake >= WAKE_PERIOD:
                self._last_wake = now
                self._changed()

    def on_event(self, event: dict[str, Any]) -> None:
        """Every trace event as the runtime makes it."""
        self.events.append(event)
        if event["event"] in ("summary", "paused", "resumed", "forced"):
            self.ended = self.ended or event["event"] == "summary"
            self._changed()

    def on_control(self, state: dict[str, Any]) -> None:
        """The controller's state whenever it changes (:meth:`skilldsl.runtime.control.RunController.state`)."""
        self.control = state
        self.control_version += 1
        stopped = state.get("stopped")
        if stopped and self.watchers and self.robot is not None and is_simulated(self.robot):
            self._overview_still(stopped["t"])   # the cell as it stands still
        self._changed()

    def close(self) -> None:
        """The run is over (also when it ended without a summary): release the overview's mirror."""
        self.ended = True
        if self._camera is not None:
            self._camera.close()
            self._camera = None
        self._changed()

    def _wrist_image(self, frames, markers, detector) -> None:
        from skilldsl.replay.wrist import annotate

        if frames:
            image = cv2.cvtColor(annotate(frames[0], detector), cv2.COLOR_RGB2BGR)
            source = jpeg_data_uri(image, WRIST_WIDTH)
            if source is not None:
                self.wrist.append({"t": round(self.robot.time - self._start, 6), "markers": sorted(markers),
                                   "src": source})

    def _overview_still(self, t: float) -> None:
        if self._camera is None:
            from skilldsl.replay.overview import OverviewCamera

            self._camera = OverviewCamera(self.robot, mirror=self._mirror)
        source = jpeg_data_uri(cv2.cvtColor(self._camera.render(), cv2.COLOR_RGB2BGR), quality=75)
        if source is not None:
            if len(self.overview) >= MAX_OVERVIEW:
                del self.overview[1::2]
            self.overview.append({"t": round(t, 6), "src": source})

    def _changed(self) -> None:
        if self.watchers and self.on_change is not None:
            self.on_change()

    # -- the server's thread -----------------------------------------------------------------------------------
    def cursor(self) -> tuple[int, int, int, int, int]:
        """How far the feed is: events, series rows, wrist images, overview stills, controller changes."""
        return (len(self.events), len(self.series.rows), len(self.wrist), len(self.overview),
                self.control_version)

    def snapshot(self) -> tuple[dict[str, Any], tuple]:
        """Everything so far in the replay page's shape, and the cursor it reaches."""
        cursor = self.cursor()
        events = self.events[:cursor[0]]
        data = replay_data(Trace(Path("live"), events)) if events else {
            "title": "waiting for the run to start", "outcome": "", "duration": 0.0, "outline": [], "events": []}
        data.update(series=self._columns(0, cursor[1]), wrist=self.wrist[:cursor[2]],
                    overview=self.overview[:cursor[3]], control=self.control, ended=self.ended)
        if not data["outcome"] or not self.ended:
            data["outcome"] = "running" if events else ""
        return strict_json(data), cursor

    def changes(self, since: tuple) -> tuple[dict[str, Any] | None, tuple]:
        """What came after cursor ``since`` (None if nothing), and the cursor it reaches. Each list comes with
        the index its first item has, so a page that already holds some of them takes only the rest."""
        cursor = self.cursor()
        if cursor == since and not self.ended:
            return None, cursor
        delta: dict[str, Any] = {"type": "update", "ended": self.ended}
        for name, index, items in (("events", 0, self.events), ("wrist", 2, self.wrist),
                                   ("overview", 3, self.overview)):
            if cursor[index] > since[index]:
                delta[name] = {"start": since[index], "items": items[since[index]:cursor[index]]}
        if cursor[1] > since[1]:
            delta["series"] = {"start": since[1], "columns": self._columns(since[1], cursor[1])}
        if cursor[4] != since[4]:
            delta["control"] = self.control
        if self.ended:
            summary = next((e for e in reversed(self.events[:cursor[0]]) if e["event"] == "summary"), None)
            delta["outcome"] = outcome_text(summary or {})
        return strict_json(delta), cursor

    def _columns(self, start: int, end: int) -> dict[str, list[float]]:
        rows = self.series.rows[start:end]
        return {name: [row[i] for row in rows] for i, name in enumerate(COLUMNS)}
