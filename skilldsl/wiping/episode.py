"""One wiping episode in the simulated cell: build the cell, run tasks/wipe_table, score it.

:func:`run_episode` compiles the task with the episode's parameters, runs it on a fresh robot of a
:class:`~skilldsl.wiping.cell.WipingCell` with the given disturbances, records the TCP path (every control
step) and scores the result from ground truth (:class:`~skilldsl.wiping.cell.PartsInZone`, scoring only):
parts in the target zone, contact-force errors while wiping, recoveries (returns to the track after leaving
it), and which skill was running when (for the path figure).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from skilldsl.errors import UserError
from skilldsl.shipped import TASKS
from skilldsl.wiping.cell import AreaTooSmall, WipingCell
from skilldsl.wiping.disturbance import Disturbance
from skilldsl.wiping.plan import WipePlan
from skilldsl.wiping.state import SERVICE, WipeState
from skilldsl.wiping.tool import tcp_to_pad

TASK = TASKS / "wipe_table.task"


@dataclass
class EpisodeSpec:
    """Task parameters of an episode (row 0's start and end (x, y) [m], rows, spacing [m], force [N]), the
    number of parts, the seed and the disturbances."""

    name: str
    start: tuple[float, float] = (0.32, -0.08)
    end: tuple[float, float] = (0.52, -0.08)
    rows: int = 3
    spacing: float = 0.08
    force: float = 10.0
    parts: int = 12
    seed: int = 0
    disturbances: tuple[Disturbance, ...] = ()
    max_time: float = 240.0
    arm: str | None = None           # a robot file or shipped arm (default the xArm6)

    def plan(self) -> WipePlan:
        return WipePlan(tuple(self.start), tuple(self.end), self.rows, self.spacing)

    def params(self) -> dict:
        return {"start": np.array([*self.start, 0.0]), "end": np.array([*self.end, 0.0]),
                "rows": float(self.rows), "spacing": self.spacing, "force": self.force}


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


class PathRecorder:
    """Robot time [s] and pad position (3,) [m] at every control step."""

    def __init__(self, time_origin: float = 0.0) -> None:
        self.samples: list[tuple[float, float, float, float]] = []
        self.time_origin = time_origin

    def __call__(self, robot) -> None:
        self.samples.append((robot.time - self.time_origin, *tcp_to_pad(robot.tcp_pose()).position))

    def array(self) -> np.ndarray:
        return np.array(self.samples) if self.samples else np.zeros((0, 4))


def run_episode(spec: EpisodeSpec, task_path: str | Path = TASK, trace: str | Path | None = None,
                recorder=None) -> EpisodeResult:
    """Run one episode (see the module docstring); ``recorder``: see :func:`run_wipe_task`."""
    return run_wipe_task(task_path, spec.params(), seed=spec.seed, disturbances=spec.disturbances,
                         parts=spec.parts, trace=trace, max_time=spec.max_time, name=spec.name, recorder=recorder,
                         arm=spec.arm)


def plan_from_params(params: dict) -> WipePlan:
    """The :class:`WipePlan` of a compiled wiping task's parameters (start, end, rows, spacing)."""
    return WipePlan((float(params["start"][0]), float(params["start"][1])),
                    (float(params["end"][0]), float(params["end"][1])),
                    int(params.get("rows", 3)), float(params.get("spacing", 0.08)))


def run_wipe_task(task_path: str | Path = TASK, params: dict | None = None, seed: int = 0,
                  disturbances=(), parts: int = 12, trace: str | Path | None = None, max_time: float = 240.0,
                  name: str = "run", recorder=None, listener=None, arm=None) -> EpisodeResult:
    """Run the wiping task at ``task_path`` in a fresh wiping cell and score it.

    ``params`` override the task's parameters (values, or strings as with ``--param``); the cell (zone, where
    the parts lie) follows the task's effective start, end, rows and spacing. ``disturbances`` are
    :class:`~skilldsl.wiping.disturbance.Disturbance` (times from the start of the run). This is what
    ``skilldsl run tasks/wipe_table.task --disturb ...`` needs. ``recorder``: a
    :class:`~skilldsl.replay.RunRecorder` (not closed here) that records the run, trace included, filming a
    second cell built like this one; it does not change the run. ``listener(outcome)``: as for
    :func:`skilldsl.runtime.loop.run`. ``arm``: the cell's arm, a shipped name or robot file (default the xArm6).
    """
    from skilldsl.api import compile as compile_task
    from skilldsl.api import load_task
    from skilldsl.runtime.loop import run
    from skilldsl.sim.description import DEFAULT_ARM

    compiled = compile_task(load_task(task_path), params or {}, arm=arm or DEFAULT_ARM)
    plan = plan_from_params(compiled.params)
    setpoint = float(compiled.params.get("force", 10.0))
    cell = WipingCell(plan, parts, seed, arm=arm)
    try:
        robot = cell.build()
    except AreaTooSmall as error:   # the task's rows, spacing and line make the area, so the task is wrong
        raise UserError(f"{error} swept by {plan.rows} row(s) {plan.spacing:g} m apart along the start-end line: "
                        "give the task more rows, a wider spacing or a longer line", str(task_path)) from None
    try:
        injector = cell.disturb(robot, disturbances)
        path = PathRecorder(robot.time)       # run-relative times, like the run's outcomes
        robot.add_step_callback(path)
        context = compiled.context(robot)
        state = WipeState()
        context.services[SERVICE] = state
        monitor = None
        if recorder is not None:
            monitor = recorder.attach(robot, mirror=cell.build)
            trace = recorder.trace_path
        result = run(compiled.tree, context, max_time=max_time, trace=trace, monitor=monitor, listener=listener,
                     metadata={"task": compiled.task.name, "episode": name, "seed": seed,
                               "disturbances": [d.to_dict() for d in disturbances]})
        in_zone = cell.scorer(robot).count()
        return _score(name, parts, setpoint, result, state, injector, path, in_zone)
    finally:
        robot.close()


def _score(name: str, parts: int, setpoint: float, result, state: WipeState, injector, recorder,
           in_zone: int) -> EpisodeResult:
    t0 = recorder.time_origin
    errors = np.array([s.force - s.setpoint for s in state.forces])
    rms = float(np.sqrt(np.mean(errors**2))) if errors.size else float("nan")
    worst = float(np.max(np.abs(errors))) if errors.size else float("nan")
    segments = [(o.node.rsplit("/", 1)[-1], o.start, o.end, o.status) for o in result.outcomes
                if o.kind in ("skill", "action")]
    runs: dict[str, int] = {}
    for node, *_ in segments:
        runs[node] = runs.get(node, 0) + 1
    # a recovery: skill 1 started right after the tool left its track, and the arm got back onto it
    recoveries = sum(1 for node, start, end, status in segments if node == "wipe_reach" and status == "SUCCESS"
                     and any(-0.05 <= start - (t - t0) < 0.5 for t, _ in state.off_track_events))
    return EpisodeResult(
        name=name, success=result.status == "SUCCESS" and in_zone == parts, status=result.status,
        reason=result.reason, duration=result.duration, parts=parts, parts_in_zone=in_zone, setpoint=setpoint,
        force_rms_error=rms, force_max_error=worst, force_samples=int(errors.size), recoveries=recoveries,
        off_track=len(state.off_track_events), disturbances=[list(d) for d in injector.log], skill_runs=runs,
        pushed_during=[_running_at(segments, start) for start, _ in injector.log],
        path=recorder.array(), segments=segments)


def _running_at(segments, time: float) -> str:
    """The skill or action (last path component) that was running at ``time`` [s], or "" between them."""
    for node, start, end, _ in segments:
        if start <= time < end and node != "wipe_plan":
            return node
    return ""
