"""Collisions of a planned motion with the table and the scene's objects, before anything moves.

:class:`CollisionWorld` is the cell's geometry without physics: a private DIRECT client holding the table, the
scene's objects (built by :func:`skilldsl.sim.scene.build_scene`, particles left out) and the arm of the robot
file (with its collision shapes, :class:`skilldsl.sim.arm.Arm`). :meth:`CollisionWorld.first_collision` puts
the arm at each sample of a :class:`~skilldsl.sim.safety.JointPlan` and asks PyBullet for the closest points
between each arm link and every other body. What counts is what the cell's collision monitor counts
(:class:`skilldsl.sim.scoring.CollisionMonitor`): any arm link touching the table (but the base standing on it)
or an object, except the fingers on a graspable object; an object held in the hand moves with the TCP and
counts when it touches the table or another object.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import pybullet as p

from skilldsl.geometry import Pose
from skilldsl.scenes.spec import SceneSpec
from skilldsl.sim.arm import Arm
from skilldsl.sim.description import RobotDescription, load_robot
from skilldsl.sim.kinematics import ArmKinematics, link_names
from skilldsl.sim.safety import JointPlan
from skilldsl.sim.scene import build_scene, world_table
from skilldsl.sim.world import World, WorldConfig

#: links of the arm that stand on the table (the base)
_BASE_LINKS = (-1, 0)
#: a held object this close [m] to what it stood on when the motion started has not left it yet
RESTING_CLEARANCE = 0.003


@dataclass(frozen=True)
class Collision:
    """Where a planned motion first touches something: ``at`` [s] from its start, what touches what."""

    at: float
    part: str       # an arm link, or the held object's name
    other: str      # "table" or an object's name

    def describe(self) -> str:
        return f"{self.part} hits {self.other} {self.at:.1f} s in"


class CollisionWorld:
    """The cell of ``scene`` for the arm ``arm`` (a robot file or shipped name), to check motions against."""

    def __init__(self, scene: SceneSpec, arm: str | RobotDescription | None = None, margin: float = 0.0) -> None:
        self.description = load_robot(arm)
        self.margin = float(margin)
        still = dataclasses.replace(scene, objects=tuple(dataclasses.replace(o, particles=0) for o in scene.objects))
        self.world = World(WorldConfig(**world_table(still)))
        self.scene = build_scene(self.world, still)
        self.arm = Arm(self.world, description=self.description)
        self._client = self.world.client
        self._links = link_names(self.arm.body, self._client)
        self._fingers = set(self.arm.joints.finger_links) | set(self.arm.joints.gripper)
        self._names = {o.body: name for name, o in self.scene.objects.items()}
        self._names[self.world.table] = "table"
        self._graspable = {o.body for o in self.scene.objects.values() if o.graspable}
        self._held: tuple[int, Pose] | None = None

    def object_pose(self, name: str) -> Pose:
        return Pose(*self.world.base_pose(self.scene.objects[name].body))

    def hold(self, name: str | None, tcp: Pose | None = None) -> None:
        """From now on object ``name`` moves with the TCP as it sits relative to ``tcp`` (None: nothing held;
        a released object stays where it was put)."""
        if name is None:
            self._held = None
            return
        body = self.scene.objects[name].body
        self._held = (body, tcp.inverse() * self.object_pose(name))

    def first_collision(self, plan: JointPlan, kinematics: ArmKinematics) -> Collision | None:
        """The first sample of ``plan`` at which something touches (see the module docstring), else None.

        A held object standing on something when the motion starts (lifted off the table by PLACE) may touch
        it until it has left it once (by :data:`RESTING_CLEARANCE`)."""
        resting: set[int] | None = None
        for time, q in zip(plan.t, plan.q, strict=True):
            self.arm.reset(q)
            if self._held is not None:
                body, in_tcp = self._held
                pose = kinematics.fk(q) * in_tcp
                p.resetBasePositionAndOrientation(body, pose.position.tolist(), pose.quaternion.tolist(),
                                                  physicsClientId=self._client)
            held_touches = self._held_touching()
            near = self._held_touching(RESTING_CLEARANCE)
            resting = near if resting is None else resting & near
            found = self._arm_touching() or next(
                ((self._names[self._held[0]], self._names[other]) for other in held_touches - resting), None)
            if found is not None:
                return Collision(float(time), *found)
        return None

    def _arm_touching(self) -> tuple[str, str] | None:
        held = self._held[0] if self._held is not None else None
        for other, name in self._names.items():
            if other == held:
                continue
            for point in p.getClosestPoints(self.arm.body, other, self.margin, physicsClientId=self._client):
                link = point[3]
                if (link in _BASE_LINKS and other == self.world.table) or (link in self._fingers
                                                                          and other in self._graspable):
                    continue
                return self._links.get(link, "the arm's base"), name
        return None

    def _held_touching(self, within: float = 0.0) -> set[int]:
        """The bodies the held object touches now (comes within ``within`` [m] of, beyond the margin)."""
        if self._held is None:
            return set()
        held = self._held[0]
        return {other for other in self._names if other != held
                and p.getClosestPoints(held, other, self.margin + within, physicsClientId=self._client)}

    def close(self) -> None:
        self.world.close()

    def __enter__(self) -> CollisionWorld:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

