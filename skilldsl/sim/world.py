"""The physics client of the simulated cell: time step, gravity, the table, and loading helpers.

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

#: Half extents [m] of the table top; its top face is the plane z = 0. It is 10 cm thick so that a particle
#: falling at a few m/s cannot cross its mid-plane within one physics step (which would push it out below).
TABLE_HALF_EXTENTS = (0.6, 0.75, 0.05)
#: Centre [m] of the table in the base frame (x, y); the arm stands near the back edge.
TABLE_CENTER_XY = (0.35, 0.0)


@dataclass(frozen=True)
class WorldConfig:
    """Settings of the physics world.

    ``time_step`` [s] is the fixed physics step; ``solver_iterations`` the constraint solver iterations per
    step; ``seed`` drives every random choice made by the world and what is built in it.
    """

    time_step: float = 1.0 / 240.0
    gravity: float = 9.81
    solver_iterations: int = 20
    seed: int = 0
    gui: bool = False
    table_friction: float = 0.8
    table_half_extents: tuple[float, float, float] = TABLE_HALF_EXTENTS
    table_center_xy: tuple[float, float] = TABLE_CENTER_XY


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

    def remove(self, body: int) -> None:
        p.removeBody(body, physicsClientId=self.client)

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
