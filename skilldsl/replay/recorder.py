"""Recording a run while it happens, without changing it.

:class:`RunRecorder` is handed the robot before the run (:meth:`RunRecorder.attach`) and returns the
runtime's per-tick ``monitor``: at ``series_hz`` of robot time it samples the robot's state
(:mod:`skilldsl.replay.series`; the simulated F/T sensor's compensation costs about 2 ms a reading) and, on
the simulated cell, renders the overview camera whenever robot time passes the next frame of the video
(``fps`` frames per second of robot time, so the video plays at the robot's pace); the wrist images come
from the cell's observation callback. The camera films a second copy of the cell, built from its scene
(:mod:`skilldsl.replay.mirror`). Nothing here commands the robot, draws from its random generators or
moves anything in its PyBullet client (the camera films a mirror of the cell), so a run with a recorder is
the run without one (tests/replay/test_recorder.py and benchmarks/bench_record.py check the traces match).
"""

from __future__ import annotations

import contextlib
import json
import sys
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

from skilldsl.replay.recording import MANIFEST, SERIES, TRACE, VIDEO, WRIST, prepare_folder
from skilldsl.replay.series import RobotSeries
from skilldsl.robot.base import Robot

DEFAULT_FPS = 5.0
DEFAULT_SERIES_HZ = 25.0


class RunRecorder:
    """Writes a recording of one run into ``folder`` (layout: :mod:`skilldsl.replay.recording`).

    ``fps``: overview video frames per second of robot time; ``series_hz``: state samples per second of robot
    time (at most one per tick); ``video=False`` records no video (nor wrist images) even on the simulated cell.
    """

    def __init__(self, folder: str | Path, fps: float = DEFAULT_FPS, video: bool = True,
                 series_hz: float = DEFAULT_SERIES_HZ) -> None:
        if not fps > 0 or not series_hz > 0:
            raise ValueError(f"recording rates must be positive, got {fps} fps and {series_hz} Hz")
        self.folder = prepare_folder(folder)
        self.fps = float(fps)
        self.series_hz = float(series_hz)
        self.with_video = video
        self.series = RobotSeries()
        self.robot: Robot | None = None
        self._camera = self._writer = self._wrist = None
        self._start = 0.0

    @property
    def trace_path(self) -> Path:
        return self.folder / TRACE

    def attach(self, robot: Robot, mirror: Callable[[], Robot] | None = None):
        """Start recording ``robot``; returns the monitor for :func:`skilldsl.runtime.loop.run`.

        ``mirror()`` builds the copy of a simulated cell the overview camera films, with the same bodies in
        the same order (default: the robot's scene, seed and settings; see :mod:`skilldsl.replay.mirror`).
        """
        self.robot = robot
        self._start = robot.time
        if self.with_video and _is_simulated(robot):
            self._film(robot, mirror)
        return self.monitor

    def _film(self, robot, mirror) -> None:
        from skilldsl.perception.aruco import MarkerDetector
        from skilldsl.replay.overview import OverviewCamera
        from skilldsl.replay.video import Mp4Writer
        from skilldsl.replay.wrist import WristImages

        self._camera = OverviewCamera(robot, mirror=mirror)
        self._writer = Mp4Writer(self.folder / VIDEO, self.fps, (self._camera.width, self._camera.height))
        detector = MarkerDetector(marker_sizes=robot.scene.marker_sizes())
        self._wrist = WristImages(self.folder / WRIST, detector, lambda: robot.time - self._start)
        robot.add_observation_callback(self._wrist)

    def monitor(self, t: float) -> None:
        """After a tick at run time ``t`` [s]: the state sample and the video frames now due."""
        if len(self.series) / self.series_hz <= t + 1e-9:
            self.series.sample(self.robot, t)
        if self._writer is None:
            return
        image = None
        while self._writer.frames / self.fps <= t + 1e-9:
            image = self._camera.render() if image is None else image
            self._writer.write(image)

    def close(self) -> Path:
        """Finish the files and write the manifest; returns the folder."""
        video = None
        if self._writer is not None:
            self._writer.close()
            self._camera.close()
            video = {"file": VIDEO, "fps": self.fps, "frames": self._writer.frames,
                     "size": [self._camera.width, self._camera.height]}
        self.series.save(self.folder / SERIES)
        manifest: dict[str, Any] = {"trace": TRACE, "series": SERIES, "video": video,
                                    "wrist": self._wrist.index if self._wrist is not None else [],
                                    "robot": type(self.robot).__name__ if self.robot is not None else None}
        (self.folder / MANIFEST).write_text(json.dumps(manifest, indent=1), encoding="utf-8")
        return self.folder


@contextlib.contextmanager
def recording(folder: str | Path | None, robot: Robot, mirror: Callable[[], Robot] | None = None
              ) -> Iterator[RunRecorder | None]:
    """A :class:`RunRecorder` into ``folder`` attached to ``robot`` (None without a folder), closed after."""
    if folder is None:
        yield None
        return
    recorder = RunRecorder(folder)
    recorder.attach(robot, mirror)
    try:
        yield recorder
    finally:
        recorder.close()


def _is_simulated(robot: Robot) -> bool:
    """Whether ``robot`` is the PyBullet cell (without importing PyBullet, which prints a banner, if it is
    not loaded: then it cannot be)."""
    module = sys.modules.get("skilldsl.sim.robot")
    return module is not None and isinstance(robot, module.PyBulletRobot)
