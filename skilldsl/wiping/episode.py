"""One wiping episode: the scene of its plan, tasks/wipe_table run in it, the scorer's verdict.

:func:`run_episode` runs the task with the episode's parameters in the scene of the episode's plan
(:func:`~skilldsl.wiping.scene.wiping_scene`: the wiper, the parts scattered from the episode's seed, the zone)
with its pushes, through the one run path (:mod:`skilldsl.launch`); the scene's scorer
(:class:`~skilldsl.wiping.scoring.PartsInZone`, ground truth, scoring only) gives the parts in the target zone,
the contact-force errors while wiping, the recoveries (returns to the track after leaving it), the pushes,
and which skill was running when (for the path figure).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from skilldsl.scenes.disturbances import Push
from skilldsl.shipped import TASKS
from skilldsl.wiping.plan import WipePlan

TASK = TASKS / "wipe_table.task"


@dataclass
class EpisodeSpec:
    """Task parameters of an episode (row 0's start and end (x, y) [m], rows, spacing [m], force [N]), the
    number of parts, the seed and the pushes."""

    name: str
    start: tuple[float, float] = (0.32, -0.08)
    end: tuple[float, float] = (0.52, -0.08)
    rows: int = 3
    spacing: float = 0.08
    force: float = 10.0
    parts: int = 12
    seed: int = 0
    disturbances: tuple[Push, ...] = ()
    max_time: float = 240.0
    arm: str | None = None           # a robot file or shipped arm (default the xArm6)

    def plan(self) -> WipePlan:
        return WipePlan(tuple(self.start), tuple(self.end), self.rows, self.spacing)

    def params(self) -> dict:
        return {"start": np.array([*self.start, 0.0]), "end": np.array([*self.end, 0.0]),
                "rows": float(self.rows), "spacing": self.spacing, "force": self.force}

    def episode(self, task_path: str | Path = TASK):
        """The :class:`~skilldsl.launch.run.Episode` of this spec: the task in the scene of its plan."""
        from skilldsl.launch.run import Episode
        from skilldsl.wiping.scene import wiping_scene

        return Episode(task_path, scene=wiping_scene(self.plan(), self.parts), arm=self.arm, params=self.params(),
                       disturbances=self.disturbances, seed=self.seed)


@dataclass
class EpisodeResult:
    """Scores of one episode (see the module docstring); ``path`` and ``segments`` feed the figure."""

    name: str
    success: bool
    status: str
    reason: str
    duration: float
    parts: int
    parts_in_zone: int
    setpoint: float
    force_rms_error: float
    force_max_error: float
    force_samples: int
    recoveries: int
    off_track: int
    disturbances: list = field(default_factory=list)
    pushed_during: list = field(default_factory=list)   # the skill running when each push began
    skill_runs: dict = field(default_factory=dict)
    path: np.ndarray | None = field(default=None, repr=False)
    segments: list = field(default_factory=list, repr=False)

    def summary(self) -> dict:
        keep = {k: v for k, v in asdict(self).items() if k not in ("path", "segments")}
        return keep


def run_episode(spec: EpisodeSpec, task_path: str | Path = TASK, trace: str | Path | None = None,
                recorder=None, listener=None) -> EpisodeResult:
    """Run one episode (see the module docstring); ``recorder``: a :class:`~skilldsl.replay.RunRecorder`
    (not closed here) that records the run, trace included; it does not change the run. ``listener(outcome)``:
    as for :func:`skilldsl.runtime.loop.run`."""
    from skilldsl.launch.run import prepare

    with prepare(spec.episode(task_path)) as run:
        result = run.tick(trace=recorder.trace_path if recorder is not None else trace, max_time=spec.max_time,
                          recorder=None if recorder is None else recorder.attach, listener=listener,
                          metadata={"episode": spec.name})
        score, scorer = result.score, run.scoring
        return EpisodeResult(name=spec.name, success=score.success, status=result.status, reason=result.reason,
                             duration=result.duration, **score.details, path=scorer.path.array(),
                             segments=scorer.segments)
