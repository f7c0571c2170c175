"""The library entry points: load a task file, run it on a robot.

    import skilldsl
    task = skilldsl.load_task("tasks/pour_drink.task")           # raises skilldsl.TaskError
    result = skilldsl.run_task(task, robot="kinematic", scene="tasks/scenes/scenario1.yaml",
                               params={"container": "drink"}, trace="run.jsonl")
    print(result.status, [(o.node, o.status) for o in result.skills()])
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from skilldsl.errors import UserError
from skilldsl.robot.base import Robot
from skilldsl.runtime.defaults import DEFAULT_MAX_TIME, DEFAULT_TICK_HZ, ROBOTS
from skilldsl.runtime.loop import run
from skilldsl.runtime.result import RunResult


def cell_runner(task):
    """The simulated cell of the first plugin ``task`` imports that brings one (:mod:`skilldsl.plugins`), or None.

    ``skilldsl run`` runs such a task there instead of in the default cell. A runner is called as
    ``runner(task_path, params=..., seed=..., trace=..., max_time=..., disturbances=[...], recorder=...,
    listener=...)`` (``listener(outcome)`` as for :func:`run_task`), the disturbances being the ``--disturb``
    texts ("at=4,duration=1.5,force=30"), parsed by the runner, and the recorder a
    :class:`skilldsl.replay.RunRecorder` or None (``--record``: the runner attaches it to its robot with a
    ``mirror`` that builds a second copy of its cell, and writes the trace to its ``trace_path``); it returns
    an object with ``status`` (str), ``success`` (bool), ``reason`` and ``duration`` and ``summary()``.
    """
    from skilldsl import plugins

    for declaration in getattr(task, "imports", ()):
        runner = plugins.cell(declaration.module)
        if runner is not None:
            return runner
    return None


def load_task(path: str | Path, trusted: bool = True):
    """Parse and validate a task file (``.task``, ``.yaml``, ``.yml``) with its includes -> ``Task`` AST.

    ``import MODULE`` in the file runs the module's code; ``trusted=False`` refuses every module that is not an
    installed plugin or part of skilldsl (docs/security.md). Raises :class:`skilldsl.TaskError` carrying every
    diagnostic of the file(s).
    """
    from skilldsl.lang.loader import load_task as lang_load_task

    return lang_load_task(path, trusted=trusted)


def make_robot(robot: str | Robot = "kinematic", scene: Any = None, seed: int = 0, task=None, arm: Any = None) -> Robot:
    """A robot by name (``kinematic`` or ``pybullet``) with ``scene``; a :class:`Robot` passes through.

    Both robots read the same scenes (docs/scenes.md): a scene file, a scene name (``scenario1``), a
    :class:`skilldsl.scenes.spec.SceneSpec` or its dict (the kinematic robot also takes a dict of marker
    poses, see :mod:`skilldsl.robot.kinematic`). Without a scene, ``skilldsl.scenes.load.default_scene(task)``
    (the cell a task is written for), else the empty cell. ``arm`` is the PyBullet robot's arm: a shipped
    name (default ``xarm6``) or a robot file (docs/robots.md), checked before anything moves.
    """
    if isinstance(robot, Robot):
        return robot
    if robot not in ROBOTS:
        raise UserError(f"unknown robot {robot!r} (available: {', '.join(ROBOTS)}, or a skilldsl.robot.Robot)")
    from skilldsl.scenes.load import default_scene

    if scene is None and task is not None:
        scene = default_scene(task)
    if robot == "kinematic":
        from skilldsl.robot.kinematic import KinematicRobot

        if arm is not None:
            raise UserError("--arm chooses the simulated arm; the kinematic robot has none (use --robot pybullet)")
        return KinematicRobot(scene)
    return _pybullet_robot(scene, seed, arm)


def _pybullet_robot(scene: Any, seed: int, arm: Any = None) -> Robot:
    from skilldsl.scenes.load import load_scene
    from skilldsl.sim import PyBulletRobot
    from skilldsl.sim.description import load_robot

    description = load_robot(arm)       # a located UserError for a robot file that cannot work
    source = str(scene) if isinstance(scene, (str, Path)) else None
    try:
        return PyBulletRobot(scene=load_scene(scene, "pybullet"), seed=seed, arm=description)
    except (TypeError, ValueError, KeyError) as error:
        raise UserError(f"invalid PyBullet scene: {error}", source) from None


def compile(task, params: Mapping[str, Any] | None = None, arm: Any = None):  # noqa: A001 - the library's verb
    """Compile a loaded ``task`` with parameter values (strings are parsed as on the command line).

    ``arm`` (a shipped robot's name, a robot file or a description; None: no robot's defaults): the task's
    parameters that the robot file's ``task_parameters`` name take the robot's values, unless ``params``
    gives them (docs/robots.md)."""
    from skilldsl.compiler.tree import compile_task
    from skilldsl.lang.loader import apply_overrides

    params = dict(params or {})
    if arm is not None:
        task = with_robot_defaults(task, arm, keep=set(params))
    text = {name: value for name, value in params.items() if isinstance(value, str)}
    typed = {name: value for name, value in params.items() if not isinstance(value, str)}
    if text:
        task = apply_overrides(task, text)
    return compile_task(task, params=typed)


def with_robot_defaults(task, arm: Any = None, keep=()):
    """``task`` with the defaults the robot file of ``arm`` (None: the default arm) gives its parameters, but
    not those named in ``keep``; a value that does not suit the parameter is the robot file's error, at the
    value."""
    from skilldsl.lang.loader import apply_overrides
    from skilldsl.sim.description import load_robot

    description = load_robot(arm)
    declared = {param.name for param in task.params}
    for default in description.task_parameters:
        if default.name not in declared or default.name in keep:
            continue
        try:
            task = apply_overrides(task, {default.name: default.value})
        except UserError as error:     # the value's message, or the task's where the value does not fit
            reason = error.message if error.path is None else str(error)
            raise UserError(f"task_parameters.{default.name}: {reason.replace(f'--param {default.name}: ', '')} "
                            f"(task '{task.name}')", description.source or description.name,
                            default.line, default.column) from None
    return task


def run_task(task, robot: str | Robot = "kinematic", params: Mapping[str, Any] | None = None, seed: int = 0,
             trace: str | Path | None = None, scene: Any = None, tick_hz: float = DEFAULT_TICK_HZ,
             max_time: float | None = DEFAULT_MAX_TIME, listener=None, recorder=None, arm: Any = None) -> RunResult:
    """Load (if a path), compile and run a task; returns the :class:`~skilldsl.runtime.loop.RunResult`.

    ``task`` is a path, a loaded ``Task`` or an already compiled one (:func:`compile`; ``params`` unused).
    ``robot`` is ``"kinematic"``, ``"pybullet"`` or a :class:`~skilldsl.robot.Robot` instance (not closed
    here); ``params`` override the task's parameter defaults (values, or strings as with ``--param``);
    ``seed`` makes the simulated robot deterministic; ``trace`` a JSON-lines trace path; ``tick_hz`` and
    ``max_time`` [s] are in robot time; ``listener(outcome)`` hears each action's outcome as it happens;
    ``recorder(robot)`` (e.g. a :class:`skilldsl.replay.RunRecorder`) is given the robot before the run and
    returns the ``monitor`` the runtime calls after every tick; ``arm`` the simulated arm (:func:`make_robot`).
    A skill whose model is missing is trained first.
    """
    if isinstance(task, (str, Path)):
        task = load_task(task)
    compiled = task if hasattr(task, "root") and hasattr(task, "context") else compile(task, params)
    task = compiled.task
    owned = not isinstance(robot, Robot)
    instance = make_robot(robot, scene, seed, task, arm)
    try:
        metadata = {"task": task.name, "path": task.path, "seed": seed}
        monitor = recorder(instance) if recorder is not None else None
        return run(compiled.tree, compiled.context(instance), tick_hz=tick_hz, max_time=max_time, trace=trace,
                   metadata=metadata, listener=listener, monitor=monitor)
    finally:
        if owned:
            instance.close()
