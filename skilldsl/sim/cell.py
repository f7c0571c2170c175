"""The seam between an experiment and the simulator: a cell, and what a person in it does.

A :class:`Cell` is what one episode runs in, as data: a scene or layout and a seed. It builds the robot (a
:class:`~skilldsl.sim.robot.PyBulletRobot` with the experiment's parts), the scorer that judges the episode
from ground truth (through :mod:`skilldsl.sim.scoring`, never through the robot), and installs the episode's
disturbances. Building twice gives the same bodies in the same order: the overview camera films a second
build (:mod:`skilldsl.replay.mirror`). The experiments' cells are :class:`skilldsl.evaluation.cell.PourCell`,
:class:`skilldsl.assembly.cell.PegRingCell` and :class:`skilldsl.wiping.cell.WipingCell`.

Disturbances act on the world, never on the control code: :func:`move_object` (a person puts an object
elsewhere), :func:`turn_held` and :func:`shift_held` (a held object slips in the fingers) and :class:`Pull`
(a hand pulls a body with a given force).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Protocol, runtime_checkable

import numpy as np
import pybullet as p


@runtime_checkable
class Cell(Protocol):
    """A simulated cell of one episode (see the module docstring)."""

    seed: int

    def build(self) -> Any:
        """A fresh robot in this cell (a PyBulletRobot); the caller closes it."""

    def scorer(self, robot, **task) -> Any:
        """What scores an episode on ``robot`` (built by :meth:`build`) from ground truth; ``task`` gives
        what the scorer needs of the compiled task (for example its parameters and marker ids)."""

    def disturb(self, robot, disturbances: Sequence) -> Any:
        """Make ``disturbances`` happen during the coming run of ``robot``."""


def move_object(robot, name: str, offset) -> bool:
    """Put object ``name`` of ``robot``'s scene, with the particles in it, ``offset`` (x, y) [m] away, at rest
    and upright as it stood; an object welded in the gripper is left alone (returns False)."""
    if robot.grasp.constraint is not None:
        return False
    item = robot.scene.objects[name]
    robot.world.shift([item.body, *item.particles], np.array([*offset, 0.0]))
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
    """Slide the object welded in ``robot``'s gripper by ``offset`` (x, y) [m] in the table plane, less its
    part along the line through the finger pads (the pads hold it there): caught off its centre, as a
    container moved while the fingers closed is; False (nothing done) when nothing is held."""
    if robot.grasp.constraint is None:
        return False
    left, right = robot.arm.link_coms(list(robot.arm.joints.finger_links))
    across = (left - right) / np.linalg.norm(left - right)
    move = np.array([*offset, 0.0])
    robot.grasp.shift(move - (move @ across) * across)
    return True


class Pull:
    """A hand pulling ``body`` of ``world``: a saturated point-to-point constraint towards a point ``reach``
    [m] along the force, re-aimed at every :meth:`apply`, so the pull has exactly the given size and
    direction."""

    def __init__(self, world, body: int, reach: float = 0.5) -> None:
        self.world, self.body, self.reach = world, body, reach
        self._constraint: int | None = None

    def apply(self, force) -> None:
        """Pull with ``force`` (3,) [N], base frame, until the next physics step."""
        force = np.asarray(force, dtype=float)
        size = float(np.linalg.norm(force))
        if size == 0:
            return
        client = self.world.client
        position, _ = p.getBasePositionAndOrientation(self.body, physicsClientId=client)
        target = (np.asarray(position) + force / size * self.reach).tolist()
        if self._constraint is None:
            self._constraint = p.createConstraint(self.body, -1, -1, -1, p.JOINT_POINT2POINT, [0, 0, 0],
                                                  [0, 0, 0], target, physicsClientId=client)
        p.changeConstraint(self._constraint, jointChildPivot=target, maxForce=size, physicsClientId=client)

    def release(self) -> None:
        if self._constraint is not None:
            p.removeConstraint(self._constraint, physicsClientId=self.world.client)
            self._constraint = None
