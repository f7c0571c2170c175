"""The library entry points: load a task file, run it on a robot.

    import skilldsl
    task = skilldsl.load_task("tasks/pour_drink.task")           # raises skilldsl.TaskError
    result = skilldsl.run_task(task, robot="kinematic", scene="tasks/scenes/scenario1.yaml",
                               params={"container": "drink"}, trace="run.jsonl")
    print(result.status, [(o.node, o.status) for o in result.skills()])

Every task takes the same path (:mod:`skilldsl.launch`): the wiping and peg-in-ring tasks run in their scenes
(``tasks/scenes/wipe_table.yaml``, ``peg_ring.yaml``) like any other, and ``result.score`` holds the verdict of
the scene's scorer.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from skilldsl.launch.binding import with_robot_defaults  # noqa: F401 - part of the library's interface
from skilldsl.launch.robots import ROBOT_KINDS, robot_kind
from skilldsl.robot.base import Robot
from skilldsl.runtime.defaults import DEFAULT_MAX_TIME, DEFAULT_TICK_HZ
from skilldsl.runtime.result import RunResult


def load_task(path: str | Path):
    """Parse and validate a task file (``.task``, ``.yaml``, ``.yml``) with its includes -> ``Task`` AST.

    Raises :class:`skilldsl.TaskError` carrying every diagnostic of the file(s).
    """
    from skilldsl.lang.loader import load_task as lang_load_task

    return lang_load_task(path)


def make_robot(robot: str | Robot = "kinematic", scene: Any = None, seed: int = 0, task=None, arm: Any = None) -> Robot:
    """A robot by kind (``kinematic``, ``pybullet``: :data:`skilldsl.launch.robots.ROBOT_KINDS`) in ``scene``;
    a :class:`Robot` passes through.

    Both robots read the same scenes (docs/scenes.md): a scene file, a scene name (``scenario1``), a
    :class:`skilldsl.scenes.spec.SceneSpec` or its dict (the kinematic robot also takes a dict of marker
    poses, see :mod:`skilldsl.robot.kinematic`). Without a scene, ``skilldsl.scenes.load.default_scene(task)``
    (the cell a task is written for), else the empty cell. ``arm`` is the PyBullet robot's arm: a shipped
    name (default ``xarm6``) or a robot file (docs/robots.md), checked before anything moves.
    """
    if isinstance(robot, Robot):
        return robot
    from skilldsl.launch.run import arm_description, resolve_scene

    kind = robot_kind(robot)
    description = arm_description(kind, arm)
    if isinstance(scene, dict) and kind.name == "kinematic":
        return kind.build(scene, seed, None)           # the kinematic robot's own dict of markers, as it is
    spec = resolve_scene("empty" if scene is None and task is None else scene, task, kind)
    return kind.build(spec, seed, description)


def compile(task, params: Mapping[str, Any] | None = None, arm: Any = None):  # noqa: A001 - the library's verb
    """Compile a loaded ``task`` with parameter values (strings are parsed as on the command line).

    ``arm`` (a shipped robot's name, a robot file or a description; None: no robot's defaults): the task's
    parameters that the robot file's ``task_parameters`` name take the robot's values, unless ``params``
    gives them (docs/robots.md)."""
    from skilldsl.launch.binding import bind

    return bind(task, params, arm=arm)


def run_task(task, robot: str | Robot = "kinematic", params: Mapping[str, Any] | None = None, seed: int = 0,
             trace: str | Path | None = None, scene: Any = None, tick_hz: float = DEFAULT_TICK_HZ,
             max_time: float | None = DEFAULT_MAX_TIME, listener=None, recorder=None, arm: Any = None,
             disturbances=()) -> RunResult:
    """Load (if a path), bind, compile and run a task in a scene; returns the
    :class:`~skilldsl.runtime.result.RunResult` (with the scene's ``score``, if it has a scorer).

    ``task`` is a path, a loaded ``Task`` or an already compiled one (:func:`compile`; ``params`` unused).
    ``robot`` is a robot kind (``"kinematic"``, ``"pybullet"``: :data:`ROBOT_KINDS`) or a
    :class:`~skilldsl.robot.Robot` instance (not closed here); ``scene`` anything
    :func:`skilldsl.scenes.load.load_scene` takes (None: the task's default scene, docs/scenes.md); ``params``
    override the task's parameter defaults (values, or strings as with ``--param``) on top of the robot file's
    (``arm``: a shipped name or a robot file; default the xArm6); ``seed`` makes the simulated robot
    deterministic; ``disturbances`` are added to the scene's (docs/scenes.md); ``trace`` a JSON-lines trace
    path; ``tick_hz`` and ``max_time`` [s] are in robot time; ``listener(outcome)`` hears each action's
    outcome as it happens; ``recorder(robot)`` (e.g. a :class:`skilldsl.replay.RunRecorder`'s ``attach``) is
    given the robot before the run and returns the ``monitor`` the runtime calls after every tick. A skill
    whose model is missing is trained first.
    """
    from skilldsl.launch.run import Episode, run_episode

    episode = Episode(task, scene=scene, robot=robot, arm=arm, params=params, disturbances=tuple(disturbances),
                      seed=seed)
    return run_episode(episode, trace=trace, tick_hz=tick_hz, max_time=max_time, listener=listener,
                       recorder=recorder)


__all__ = ["ROBOT_KINDS", "compile", "load_task", "make_robot", "run_task", "with_robot_defaults"]
