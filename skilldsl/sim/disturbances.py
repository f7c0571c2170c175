"""Disturbances applied to the simulated cell: what a person in it does (the declared list:
:mod:`skilldsl.scenes.disturbances`).

They act on the world and the camera, never on the control code: :func:`move_object` (an object put
elsewhere), :func:`turn_held` and :func:`shift_held` (the held object slipping), :class:`Pull` (a hand pulling
a body with a given
force), the camera covered (:meth:`skilldsl.sim.camera.WristCamera.occlude`). :func:`apply_disturbances`
installs a run's list on a :class:`~skilldsl.sim.robot.PyBulletRobot`, each timed from the start of the run;
each :class:`Applied` keeps what actually happened (``log``: (start, end) of each occurrence, run time [s]).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pybullet as p

from skilldsl.scenes.disturbances import Disturbance, Move, Occlusion, Push, Shift, Slip

#: how far [m] ahead of the pushed body the pulling point is kept (the constraint then always saturates)
PULL_REACH = 0.5


def move_object(robot, name: str, offset) -> bool:
    """Put object ``name`` of ``robot``'s scene, with the particles in it, ``offset`` (x, y) [m] away, at rest
    and upright as it stood; an object welded in the gripper is left alone (returns False)."""
    if robot.grasp.constraint is not None:
        return False
    item = robot.scene.objects[name]
    robot.world.shift(item.bodies(), np.array([*offset, 0.0]))
    if robot.config.objects_sleep:     # put down elsewhere: it settles there (nothing may touch it)
        robot.world.wake(item.bodies())
    return True


def turn_held(robot, angle_deg: float) -> bool:
    """Turn the object welded in ``robot``'s gripper by ``angle_deg`` about the line through its finger pads,
    as a bump against the hand makes it slip; False (nothing done) when nothing is held."""
    if robot.grasp.constraint is None:
        return False
    left, right = robot.arm.link_coms(list(robot.arm.joints.finger_links))
    robot.grasp.turn(left - right, np.radians(angle_deg), (left + right) / 2)
    return True


def shift_held(robot, offset) -> bool:
    """Slide the object welded in ``robot``'s gripper by ``offset`` (x, y) [m] in the table plane, less its part
    along the line through the finger pads (the pads hold it there): held off its centre, as a container moved
    while the fingers closed on it is; False (nothing done) when nothing is held."""
    if robot.grasp.constraint is None:
        return False
    left, right = robot.arm.link_coms(list(robot.arm.joints.finger_links))
    across = (left - right) / np.linalg.norm(left - right)
    move = np.array([*offset, 0.0])
    robot.grasp.shift(move - (move @ across) * across)
    return True


class Pull:
    """A hand pulling ``link`` of ``body`` (-1: its base) of ``world``: a saturated point-to-point constraint
    towards a point ``reach`` [m] along the force, re-aimed at every :meth:`apply`, so the pull has exactly the
    given size and direction."""

    def __init__(self, world, body: int, reach: float = PULL_REACH, link: int = -1) -> None:
        self.world, self.body, self.reach, self.link = world, body, reach, link
        self._constraint: int | None = None

    def apply(self, force) -> None:
        """Pull with ``force`` (3,) [N], base frame, until the next physics step."""
        force = np.asarray(force, dtype=float)
        size = float(np.linalg.norm(force))
        if size == 0:
            return
        client = self.world.client
        if self.link < 0:
            position, _ = p.getBasePositionAndOrientation(self.body, physicsClientId=client)
        else:
            position = p.getLinkState(self.body, self.link, physicsClientId=client)[0]
        target = (np.asarray(position) + force / size * self.reach).tolist()
        if self._constraint is None:
            self._constraint = p.createConstraint(self.body, self.link, -1, -1, p.JOINT_POINT2POINT, [0, 0, 0],
                                                  [0, 0, 0], target, physicsClientId=client)
        p.changeConstraint(self._constraint, jointChildPivot=target, maxForce=size, physicsClientId=client)

    def release(self) -> None:
        if self._constraint is not None:
            p.removeConstraint(self._constraint, physicsClientId=self.world.client)
            self._constraint = None


class Applied:
    """One disturbance installed on a robot: ``disturbance`` and ``log``, the (start, end) of each time it
    happened [s of run time]."""

    def __init__(self, disturbance: Disturbance, t0: float) -> None:
        self.disturbance, self.t0 = disturbance, t0
        self.log: list[tuple[float, float]] = []

    def to_dict(self) -> dict:
        return {**self.disturbance.to_dict(), "happened": [list(entry) for entry in self.log]}


class _Pushes:
    """The pushes of a run on one body, as one control-rate callback (one pull at a time, the earliest first)."""

    def __init__(self, robot, pushes: list[Applied], t0: float) -> None:
        body, link = (robot.scene.tool, -1) if robot.scene.tool is not None else (robot.arm.body,
                                                                                    robot.arm.joints.flange_link)
        self.pull = Pull(robot.world, body, PULL_REACH, link)
        self.pushes = sorted(pushes, key=lambda a: a.disturbance.at)
        self.t0 = t0
        self._active: Applied | None = None

    def __call__(self, robot) -> None:
        now = robot.time - self.t0
        current = next((a for a in self.pushes if a.disturbance.at <= now < a.disturbance.end), None)
        if current is not self._active:
            self.pull.release()
            self._active = current
            if current is not None:
                current.log.append((now, current.disturbance.end))
        if current is not None:
            self.pull.apply(current.disturbance.force)


class _Once:
    """A control-rate callback that makes a move, a slip or a shift happen once, at its time (a slip or a
    shift: once something is held)."""

    def __init__(self, applied: Applied) -> None:
        self.applied, self.done = applied, False

    def __call__(self, robot) -> None:
        d = self.applied.disturbance
        now = robot.time - self.applied.t0
        if self.done or now < d.at:
            return
        if isinstance(d, Move):
            self.done = True
            if move_object(robot, d.object, d.offset):
                self.applied.log.append((now, now))
        elif turn_held(robot, d.angle) if isinstance(d, Slip) else shift_held(robot, d.offset):
            self.done = True
            self.applied.log.append((now, now))


def apply_disturbances(robot, disturbances: Sequence[Disturbance]) -> list[Applied]:
    """Install ``disturbances`` on ``robot`` (a PyBulletRobot), timed from now (the start of the run)."""
    t0 = robot.time
    applied = [Applied(d, t0) for d in disturbances]
    for item in applied:
        d = item.disturbance
        if isinstance(d, Move) and d.object not in robot.scene.objects:
            raise KeyError(f"move: the scene has no object {d.object!r} (its objects: "
                           f"{', '.join(robot.scene.objects) or 'none'})")
        if isinstance(d, Occlusion):
            robot.camera.occlude(t0 + d.at, t0 + d.at + d.duration)
            item.log.append((d.at, d.at + d.duration))
        elif isinstance(d, (Move, Slip, Shift)):
            robot.add_step_callback(_Once(item))
    pushes = [item for item in applied if isinstance(item.disturbance, Push)]
    if pushes:
        robot.add_step_callback(_Pushes(robot, pushes, t0))
    return applied
