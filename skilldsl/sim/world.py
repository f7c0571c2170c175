"""The physics client of the simulated cell: time step, gravity, the table, and the primitives experiments
build and act with (shapes, bodies, welds, collision filters, shifting bodies, mirroring another world).

The robot base frame is the world frame: its origin is at the foot of the arm, on the table top (z = 0), x
pointing away from the robot over the table. One :class:`World` owns one PyBullet client (DIRECT unless
``gui=True``), so several worlds can live in one process.

>>> world = World(WorldConfig(seed=3))
>>> world.step(240)          # one second of simulated time at the default 240 Hz
>>> round(world.time, 6)
1.0
>>> world.close()
"""

from __future__ import annotations

import contextlib
import os
import sys
from dataclasses import dataclass

import numpy as np
import pybullet as p
import pybullet_data

from skilldsl.geometry import Pose

#: Half extents [m] of the table top; its top face is the plane z = 0. It is 10 cm thick so that a particle
#: falling at a few m/s cannot cross its mid-plane within one physics step (which would push it out below).
TABLE_HALF_EXTENTS = (0.6, 0.75, 0.05)
#: Centre [m] of the table in the base frame (x, y); the arm stands near the back edge.
TABLE_CENTER_XY = (0.35, 0.0)


@dataclass(frozen=True)
class WorldConfig:
    """Settings of the physics world.

    ``time_step`` [s] is the fixed physics step; ``solver_iterations`` the constraint solver iterations per
    step, in each of which the joints, joint motors and welds are solved ``joint_iterations`` times (PyBullet's
    ``numNonContactInnerIterations``: few contact iterations with stiff welds and motors); ``seed`` drives
    every random choice made by the world and what is built in it. ``rolling_friction`` gives the particles
    and containers built in the world rolling and spinning friction: each of their contacts then carries
    three more solver rows, a quarter of a pour's step time, and a pour ends the same without
    (docs/performance.md, issue 29), so it is off by default.
    """

    time_step: float = 1.0 / 240.0
    gravity: float = 9.81
    solver_iterations: int = 20
    joint_iterations: int = 1
    seed: int = 0
    gui: bool = False
    table_friction: float = 0.8
    table_half_extents: tuple[float, float, float] = TABLE_HALF_EXTENTS
    table_center_xy: tuple[float, float] = TABLE_CENTER_XY
    rolling_friction: bool = False


@dataclass(frozen=True)
class Shape:
    """Collision and visual shapes of a body to be (-1: none)."""

    collision: int
    visual: int


@contextlib.contextmanager
def quiet_stderr():
    """Silence C-level stderr (PyBullet's URDF importer warnings) for the duration of the block."""
    try:
        fd = sys.stderr.fileno()
    except (AttributeError, OSError, ValueError):
        yield
        return
    saved = os.dup(fd)
    try:
        with open(os.devnull, "w") as devnull:
            os.dup2(devnull.fileno(), fd)
        yield
    finally:
        os.dup2(saved, fd)
        os.close(saved)


class World:
    """A PyBullet physics client with a table, stepped at a fixed time step."""

    def __init__(self, config: WorldConfig | None = None) -> None:
        self.config = config or WorldConfig()
        mode = p.GUI if self.config.gui else p.DIRECT
        self.client = p.connect(mode)
        if self.client < 0:
            raise RuntimeError("could not connect to the PyBullet physics server")
        self.rng = np.random.default_rng(self.config.seed)
        self._steps = 0
        p.resetSimulation(physicsClientId=self.client)
        p.setAdditionalSearchPath(pybullet_data.getDataPath(), physicsClientId=self.client)
        p.setTimeStep(self.config.time_step, physicsClientId=self.client)
        p.setPhysicsEngineParameter(
            numSolverIterations=self.config.solver_iterations,
            numNonContactInnerIterations=self.config.joint_iterations,
            deterministicOverlappingPairs=1,
            physicsClientId=self.client,
        )
        p.setGravity(0.0, 0.0, -self.config.gravity, physicsClientId=self.client)
        self.table = self._make_table()

    # -- time -----------------------------------------------------------------------------------------------
    @property
    def time_step(self) -> float:
        """Physics step [s]."""
        return self.config.time_step

    @property
    def time(self) -> float:
        """Simulated time [s] since the world was created."""
        return self._steps * self.config.time_step

    @property
    def steps(self) -> int:
        """Physics steps taken so far."""
        return self._steps

    def step(self, n: int = 1) -> None:
        """Advance the physics by ``n`` fixed steps."""
        for _ in range(n):
            p.stepSimulation(physicsClientId=self.client)
        self._steps += n

    # -- building ---------------------------------------------------------------------------------------------
    def _make_table(self) -> int:
        half = self.config.table_half_extents
        center = (self.config.table_center_xy[0], self.config.table_center_xy[1], -half[2])
        shape = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=self.client)
        visual = p.createVisualShape(
            p.GEOM_BOX, halfExtents=half, rgbaColor=(0.62, 0.55, 0.45, 1.0), physicsClientId=self.client
        )
        body = p.createMultiBody(0.0, shape, visual, center, physicsClientId=self.client)
        p.changeDynamics(body, -1, lateralFriction=self.config.table_friction, physicsClientId=self.client)
        return body

    def load_urdf(self, path: str, position=(0, 0, 0), quaternion=(0, 0, 0, 1), **kwargs) -> int:
        """Load a URDF (paths relative to pybullet_data work) without the importer's warnings."""
        with quiet_stderr():
            return p.loadURDF(path, position, quaternion, physicsClientId=self.client, **kwargs)

    def set_solver_iterations(self, iterations: int) -> None:
        """Constraint solver iterations per physics step (stiffer welds and contacts, slower steps)."""
        p.setPhysicsEngineParameter(numSolverIterations=iterations, physicsClientId=self.client)

    def remove(self, body: int) -> None:
        p.removeBody(body, physicsClientId=self.client)

    # -- parts: primitives that experiments build their objects from -----------------------------------------
    def box_shape(self, half_extents, color, collision: bool = True) -> Shape:
        """A box of ``half_extents`` [m] (no collision shape if ``collision`` is false: a painted patch)."""
        c = self.client
        solid = p.createCollisionShape(p.GEOM_BOX, halfExtents=half_extents, physicsClientId=c) if collision else -1
        visual = p.createVisualShape(p.GEOM_BOX, halfExtents=half_extents, rgbaColor=color, physicsClientId=c)
        return Shape(solid, visual)

    def box_array_shape(self, half_extents, positions, orientations) -> Shape:
        """One compound shape of boxes (at most 16) at ``positions`` with ``orientations`` in the body frame."""
        c, kinds = self.client, [p.GEOM_BOX] * len(half_extents)
        solid = p.createCollisionShapeArray(kinds, halfExtents=half_extents, collisionFramePositions=positions,
                                            collisionFrameOrientations=orientations, physicsClientId=c)
        visual = p.createVisualShapeArray(kinds, halfExtents=half_extents, visualFramePositions=positions,
                                          visualFrameOrientations=orientations, physicsClientId=c)
        return Shape(solid, visual)

    def hull_shape(self, vertices, radius: float, length: float, color) -> Shape:
        """The convex hull of ``vertices`` [m], drawn as a cylinder of ``radius`` and ``length`` along z."""
        c = self.client
        solid = p.createCollisionShape(p.GEOM_MESH, vertices=vertices, physicsClientId=c)
        visual = p.createVisualShape(p.GEOM_CYLINDER, radius=radius, length=length,
                                     visualFramePosition=[0.0, 0.0, length / 2], rgbaColor=color, physicsClientId=c)
        return Shape(solid, visual)

    def add_body(self, shape: Shape, position, orientation=None, mass: float = 0.0) -> int:
        """A rigid body of ``shape`` at ``position`` (and ``orientation``, xyzw); ``mass`` 0 fixes it."""
        pose = [list(position)] + ([list(orientation)] if orientation is not None else [])
        return p.createMultiBody(mass, shape.collision, shape.visual, *pose, physicsClientId=self.client)

    def set_dynamics(self, body: int, **settings) -> None:
        """Contact and friction settings of a body's base (PyBullet's ``changeDynamics`` keywords)."""
        p.changeDynamics(body, -1, physicsClientId=self.client, **settings)

    def paint(self, body: int, color) -> None:
        p.changeVisualShape(body, -1, rgbaColor=color, physicsClientId=self.client)

    def ignore_collisions(self, body: int, other: int) -> None:
        """No contacts between any link of ``body`` and the base of ``other``."""
        for link in range(-1, p.getNumJoints(body, physicsClientId=self.client)):
            p.setCollisionFilterPair(body, other, link, -1, 0, physicsClientId=self.client)

    def weld(self, body: int, link: int, child: int, child_pose, max_force: float, erp: float | None = None) -> int:
        """Fix ``child`` (now at ``child_pose``, a :class:`~skilldsl.geometry.Pose`) rigidly to ``link`` of
        ``body`` (-1: its base); returns the constraint."""
        c = self.client
        if link < 0:
            parent = Pose(*self.base_pose(body))
        else:
            parent = Pose(*p.getLinkState(body, link, computeForwardKinematics=True, physicsClientId=c)[:2])
        relative = parent.inverse() * child_pose   # constraint frames are relative to the centre of mass
        constraint = p.createConstraint(body, link, child, -1, p.JOINT_FIXED, [0, 0, 0],
                                        parentFramePosition=relative.position.tolist(), childFramePosition=[0, 0, 0],
                                        parentFrameOrientation=relative.quaternion.tolist(),
                                        childFrameOrientation=[0, 0, 0, 1], physicsClientId=c)
        p.changeConstraint(constraint, maxForce=max_force, **({} if erp is None else {"erp": erp}),
                           physicsClientId=c)
        return constraint

    # -- interventions: what a person in the cell does -----------------------------------------------------------
    def shift(self, bodies, offset) -> None:
        """Put ``bodies`` ``offset`` (3,) [m] away, at rest, orientation unchanged."""
        for body in bodies:
            position, orientation = p.getBasePositionAndOrientation(body, physicsClientId=self.client)
            p.resetBasePositionAndOrientation(body, (np.asarray(position) + offset).tolist(), orientation,
                                              physicsClientId=self.client)
            p.resetBaseVelocity(body, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0], physicsClientId=self.client)

    def sleep(self, bodies) -> None:
        """Put ``bodies`` (rigid bodies: base only) to sleep: they stay as they are and cost no physics until an
        awake body touches them (Bullet wakes their island) or :meth:`wake` wakes them; once awake they may fall
        asleep again by Bullet's own rule (slow for 2 s)."""
        for body in bodies:
            p.changeDynamics(body, -1, activationState=p.ACTIVATION_STATE_ENABLE_SLEEPING | p.ACTIVATION_STATE_SLEEP,
                             physicsClientId=self.client)

    def wake(self, bodies) -> None:
        """Wake ``bodies`` put to sleep with :meth:`sleep` (nothing touched them, but they must move)."""
        for body in bodies:
            p.changeDynamics(body, -1, activationState=p.ACTIVATION_STATE_WAKE_UP, physicsClientId=self.client)

    def copy_state_from(self, source: World) -> None:
        """Every body's base pose and joint angles from ``source`` (bodies matched by id), read with queries
        that compute nothing there."""
        bodies = min(p.getNumBodies(physicsClientId=source.client), p.getNumBodies(physicsClientId=self.client))
        for index in range(bodies):
            body = p.getBodyUniqueId(index, physicsClientId=source.client)
            position, orientation = p.getBasePositionAndOrientation(body, physicsClientId=source.client)
            p.resetBasePositionAndOrientation(body, position, orientation, physicsClientId=self.client)
            joints = p.getNumJoints(body, physicsClientId=source.client)
            if joints:
                states = p.getJointStates(body, list(range(joints)), physicsClientId=source.client)
                for joint, state in enumerate(states):
                    p.resetJointState(body, joint, state[0], physicsClientId=self.client)

    # -- queries ------------------------------------------------------------------------------------------------
    def base_pose(self, body: int) -> tuple[np.ndarray, np.ndarray]:
        """(position (3,), quaternion xyzw (4,)) of a body's base."""
        pos, quat = p.getBasePositionAndOrientation(body, physicsClientId=self.client)
        return np.asarray(pos), np.asarray(quat)

    def close(self) -> None:
        """Disconnect the physics client (idempotent)."""
        if self.client is not None and self.client >= 0:
            with contextlib.suppress(p.error):
                p.disconnect(physicsClientId=self.client)
        self.client = -1

    def __enter__(self) -> World:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
