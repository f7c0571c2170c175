"""The robot kinds a run can use (``skilldsl run --robot KIND``, ``skilldsl.run_task(robot=KIND)``).

One table, :data:`ROBOT_KINDS`: a :class:`RobotKind` says how to build the robot in a scene and what it
takes. Importing this module imports no robot (``skilldsl run --help`` lists the kinds from it); each kind's
``build`` imports its robot when called. A new kind (a real arm through its SDK) is one
:func:`register_robot_kind` call with its build function; its options (an address) reach ``build`` as
keyword arguments.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from skilldsl.errors import UserError


@dataclass(frozen=True)
class RobotKind:
    """A kind of robot: ``build(scene, seed, arm, **options)`` returns a :class:`skilldsl.robot.Robot` in
    ``scene`` (a :class:`~skilldsl.scenes.spec.SceneSpec`); ``arm`` is the
    :class:`~skilldsl.sim.description.RobotDescription` of its robot file when ``has_arm`` (the kind then takes
    ``--arm`` and the robot file's task-parameter defaults), else None. ``disturbances``: whether the kind can
    apply the scene's and the command line's disturbances; ``scored``: whether the scene's scorer can judge a
    run on it (it reads the ground truth of a simulated world; a dry run has none). ``scene_robot``: what the
    scene loader checks a scene file for (``"pybullet"``: what only the kinematic robot can do is refused)."""

    name: str
    description: str
    build: Callable[..., Any]
    has_arm: bool = True
    disturbances: bool = False
    scored: bool = False
    scene_robot: str | None = None


def _build_kinematic(scene, seed: int, arm, **options):
    from skilldsl.robot.kinematic import KinematicRobot

    return KinematicRobot(scene, **options)


def _build_pybullet(scene, seed: int, arm, **options):
    from skilldsl.sim import PyBulletRobot

    try:
        return PyBulletRobot(scene=scene, seed=seed, arm=arm, **options)
    except (TypeError, ValueError, KeyError) as error:
        raise UserError(f"invalid PyBullet scene: {error}") from None


def _build_xarm(scene, seed: int, arm, **options):
    from skilldsl.xarm.connect import make_xarm

    return make_xarm(scene, seed, arm, **options)


#: every robot kind by name, in the order ``--help`` shows them
ROBOT_KINDS: dict[str, RobotKind] = {}


def register_robot_kind(kind: RobotKind) -> RobotKind:
    """Make ``kind`` a robot runs can use (a later registration of a name replaces the earlier)."""
    ROBOT_KINDS[kind.name] = kind
    return kind


def robot_kind(name: str) -> RobotKind:
    """The kind called ``name``; a :class:`UserError` naming the kinds there are."""
    if name not in ROBOT_KINDS:
        raise UserError(f"unknown robot {name!r} (available: {', '.join(ROBOT_KINDS)}, or a skilldsl.robot.Robot)")
    return ROBOT_KINDS[name]


register_robot_kind(RobotKind("pybullet", "the simulated cell (an arm of a robot file, the xArm6 by default), "
                              "headless", _build_pybullet, has_arm=True, disturbances=True, scored=True,
                              scene_robot="pybullet"))
register_robot_kind(RobotKind("kinematic", "a dry run without physics in the scene's marker poses (not scored)",
                              _build_kinematic, has_arm=False))
register_robot_kind(RobotKind("xarm", "a real UFACTORY xArm through its SDK (--address, or --dry-run against the "
                              "simulated cell; docs/real-cell.md)", _build_xarm, has_arm=True, scene_robot="pybullet"))
