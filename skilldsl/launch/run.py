"""One run of a task: an :class:`Episode` (what it is a function of) prepared into a :class:`Run` and ticked.

:func:`prepare` loads the task (if a path), binds the robot file's defaults and the parameter overrides,
compiles, and resolves the scene (the one given, else the task's default: docs/scenes.md), its disturbances
and its scorer; the robot is built in the scene when first needed. :meth:`Run.tick` makes the scorer,
applies the disturbances, runs the tree on the robot's clock and scores the run:
:attr:`~skilldsl.runtime.result.RunResult.score` holds the verdict when the scene (or the episode) names a
scorer. ``skilldsl run``, :func:`skilldsl.run_task` and every campaign episode take this path.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from skilldsl.errors import UserError
from skilldsl.launch.robots import RobotKind, robot_kind
from skilldsl.launch.scoring import RunInfo, make_scorer
from skilldsl.robot.base import Robot
from skilldsl.runtime.defaults import DEFAULT_MAX_TIME, DEFAULT_TICK_HZ
from skilldsl.runtime.result import RunResult


@dataclass(frozen=True)
class Episode:
    """What a run is a function of.

    ``task``: a task file, a loaded ``Task`` or a compiled one; ``scene``: anything
    :func:`~skilldsl.scenes.load.load_scene` takes (None: the task's default scene); ``robot``: a robot kind
    (:mod:`skilldsl.launch.robots`) or a :class:`~skilldsl.robot.Robot` (used as it is, not closed here);
    ``arm``: the robot file (a shipped name or a path; None: the kind's default); ``params``: parameter
    overrides (values, or text as with ``--param``); ``disturbances``: declared disturbances
    (:mod:`skilldsl.scenes.disturbances`: records, mappings or the command line's text), applied after the
    scene's own; ``seed``: drives the simulated cell and its scattered parts; ``scorer``: a scorer to use
    instead of the scene's (a name or a :class:`~skilldsl.scenes.fixtures.ComponentSpec`); ``robot_options``:
    keyword arguments for the robot kind's ``build``.
    """

    task: Any
    scene: Any = None
    robot: str | Robot = "pybullet"
    arm: Any = None
    params: Mapping[str, Any] | Sequence[str] | None = None
    disturbances: Sequence[Any] = ()
    seed: int = 0
    scorer: Any = None
    robot_options: Mapping[str, Any] = field(default_factory=dict)


def prepare(episode: Episode) -> Run:
    """``episode`` loaded, bound, compiled and its scene resolved (see the module docstring); every error a user
    can cause is a :class:`~skilldsl.errors.UserError`, before any robot exists."""
    from skilldsl.lang.loader import load_task
    from skilldsl.launch.binding import bind

    kind = None if isinstance(episode.robot, Robot) else robot_kind(episode.robot)
    task = load_task(episode.task) if isinstance(episode.task, (str, Path)) else episode.task
    description = arm_description(kind, episode.arm)
    if _is_compiled(task):
        compiled = task
    else:
        compiled = bind(task, episode.params, arm=description)
    scene = resolve_scene(episode.scene, compiled.task, kind)
    disturbances = _disturbances(scene, episode.disturbances)
    if disturbances and kind is not None and not kind.disturbances:
        raise UserError(f"the {kind.name} robot applies no disturbances ({_what(disturbances)}): it has no "
                        "physics and no camera to disturb; use --robot pybullet")
    scorer = _component(episode.scorer) if episode.scorer is not None else scene.scorer
    if kind is None or not kind.scored:
        scorer = None       # a dry run (or a robot of the caller's) has no ground truth to judge from
    if scorer is not None:
        from skilldsl.scenes.components import bind_options, scorer_declaration

        bind_options(scorer_declaration(scorer.kind), scorer.options)     # a bad option fails before the robot
    return Run(episode, compiled, scene, kind, description, disturbances, scorer)


class Run:
    """A prepared run (see :func:`prepare`): ``compiled`` task, ``scene`` (a SceneSpec), ``disturbances``,
    ``scorer`` (a ComponentSpec or None); :attr:`robot` is built on first use. Close it (or use it as a
    context manager) to close the robot it built."""

    def __init__(self, episode: Episode, compiled, scene, kind: RobotKind | None, description, disturbances,
                 scorer) -> None:
        self.episode, self.compiled, self.scene, self.kind = episode, compiled, scene, kind
        self.description, self.disturbances, self.scorer = description, tuple(disturbances), scorer
        self._robot: Robot | None = episode.robot if kind is None else None
        self.scoring = None          # the scorer object of the run, once ticked

    @property
    def task(self):
        return self.compiled.task

    @property
    def robot(self) -> Robot:
        """The robot in the scene, built now if it is not yet."""
        if self._robot is None:
            try:
                self._robot = self.kind.build(self.scene, self.episode.seed, self.description,
                                              **dict(self.episode.robot_options))
            except UserError as error:       # a scene the robot cannot build: the scene file's error
                source = self.episode.scene if isinstance(self.episode.scene, (str, Path)) else None
                if error.path is None and source is not None:
                    raise UserError(error.message, str(source)) from None
                raise
        return self._robot

    def tick(self, trace: str | Path | None = None, tick_hz: float = DEFAULT_TICK_HZ,
             max_time: float | None = DEFAULT_MAX_TIME, listener: Callable | None = None,
             recorder: Callable | None = None, services: Mapping[str, Any] | None = None,
             after: Callable | None = None, metadata: Mapping[str, Any] | None = None) -> RunResult:
        """Run the tree once and score it.

        ``trace``: a JSON-lines trace path; ``listener(outcome)`` hears each action's outcome as it ends;
        ``recorder(robot)`` (a :meth:`skilldsl.replay.RunRecorder.attach`) returns the per-tick monitor;
        ``services`` are shared with the leaves (``RunContext.services``, e.g. a BLS store that outlives the
        run); ``after(robot, scorer)`` runs once the tree has ended, before the scorer's verdict (a scripted
        check, e.g. lifting what was picked); ``metadata`` goes into the trace's start event.
        """
        from skilldsl.runtime.loop import run
        from skilldsl.runtime.trace import node_paths

        robot = self.robot
        context = self.compiled.context(robot)
        context.services.update(services or {})
        info = RunInfo(self.compiled, self.scene, context, self.episode.seed)
        scorer = make_scorer(self.scorer, robot, info) if self.scorer is not None else None
        self.scoring = scorer
        if self.disturbances:
            from skilldsl.sim.disturbances import apply_disturbances

            try:
                info.disturbances = apply_disturbances(robot, self.disturbances)
            except KeyError as error:
                raise UserError(f"disturbance {error.args[0]}") from None
        hear = _listener(listener, scorer, self.compiled.root, node_paths)
        monitor = recorder(robot) if recorder is not None else None
        head = {"task": self.task.name, "path": self.task.path, "seed": self.episode.seed,
                "scene": self.scene.name, **({"disturbances": [d.to_dict() for d in self.disturbances]}
                                             if self.disturbances else {}), **dict(metadata or {})}
        result = run(self.compiled.tree, context, tick_hz=tick_hz, max_time=max_time, trace=trace,
                     metadata=head, listener=hear, monitor=monitor)
        if after is not None:
            after(robot, scorer)
        if scorer is not None:
            result.score = scorer.score(result)
            result.score.scorer = self.scorer.kind
        return result

    def close(self) -> None:
        """Close the robot this run built (a robot the episode brought stays open)."""
        if self._robot is not None and self.kind is not None:
            self._robot.close()
        self._robot = None

    def __enter__(self) -> Run:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def run_episode(episode: Episode, **tick) -> RunResult:
    """:func:`prepare` ``episode``, tick it once (``tick``: :meth:`Run.tick`'s arguments) and close the robot."""
    with prepare(episode) as prepared:
        return prepared.tick(**tick)


def _is_compiled(task) -> bool:
    return hasattr(task, "root") and hasattr(task, "context")


def arm_description(kind: RobotKind | None, arm):
    """The robot file of a kind that has an arm (``arm`` or the default), checked now; None for one without."""
    if kind is None or not kind.has_arm:
        if arm is not None:
            name = "the given robot" if kind is None else f"the {kind.name} robot"
            raise UserError(f"--arm chooses the simulated arm; {name} has none (use --robot pybullet)")
        return None
    from skilldsl.sim.description import load_robot

    return load_robot(arm)       # a located UserError for a robot file that cannot work


def resolve_scene(scene, task, kind: RobotKind | None):
    """The run's SceneSpec: ``scene`` (a spec, dict, name or file), else the task's default scene."""
    from skilldsl.scenes.load import default_scene, load_scene

    if kind is None and scene is None:
        from skilldsl.scenes.spec import SceneSpec

        return SceneSpec()
    if scene is None:
        return default_scene(task)
    try:
        return load_scene(scene, kind.scene_robot if kind is not None else None)
    except (TypeError, ValueError) as error:
        raise UserError(f"invalid scene: {error}", str(scene) if isinstance(scene, (str, Path)) else None) from None


def _disturbances(scene, extra) -> tuple:
    from skilldsl.scenes.disturbances import disturbances_from_cli, parse_disturbance

    own = tuple(disturbances_from_cli([d])[0] if isinstance(d, str) else parse_disturbance(d) for d in extra)
    return (*scene.disturbances, *own)


def _what(disturbances) -> str:
    return ", ".join(sorted({d.kind for d in disturbances}))


def _component(scorer):
    from skilldsl.scenes.fixtures import ComponentSpec

    return scorer if isinstance(scorer, ComponentSpec) else ComponentSpec.from_data(scorer)


def _listener(listener, scorer, root, node_paths):
    """The runtime's listener: the scorer hears each outcome (with its node), then ``listener``."""
    hear = getattr(scorer, "hear", None)
    if hear is None:
        return listener
    paths = node_paths(root)
    by_path = {paths[node.id]: node for node in root.iterate()}

    def both(outcome) -> None:
        hear(outcome, by_path.get(outcome.node))
        if listener is not None:
            listener(outcome)

    return both

