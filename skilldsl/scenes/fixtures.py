"""The parts of a scene beyond its objects: where the arm starts, the tool on its flange, painted patches,
parts scattered by a seeded rule, physics settings and the components a plugin brings (docs/scenes.md).

Plain data, like :mod:`skilldsl.scenes.spec` (which holds them in a :class:`~skilldsl.scenes.spec.SceneSpec`);
the simulated cell builds them (:mod:`skilldsl.sim.scene`), the kinematic robot uses ``start`` alone.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from skilldsl.files.datafile import pose_from_data
from skilldsl.geometry import Pose

TOOL_KINDS = ("block", "peg")


@dataclass(frozen=True)
class StartSpec:
    """Where the arm starts: its TCP at ``position`` [m] with ``rpy_deg`` or ``quaternion``.

    The kinematic robot starts there. The simulated arm is built in the robot file's posture ``posture`` (one
    that puts the TCP there; where the robot file has none, the IK of the pose from home). Without a
    ``posture``, the arm is built at home and, once the scene has come to rest, placed at the pose (the IK
    from the robot file's posture ``ik_seed``, default home), as an experimenter jogs an arm to a start
    position; the cell then rests ``settle_s`` [s] (with the tool mounted) before its clock starts.
    """

    position: tuple[float, float, float]
    rpy_deg: tuple[float, float, float] | None = None
    quaternion: tuple[float, float, float, float] | None = None
    posture: str | None = None
    ik_seed: str | None = None
    settle_s: float = 0.0

    def pose(self) -> Pose:
        return pose_from_data({"position": self.position, "rpy_deg": self.rpy_deg, "quaternion": self.quaternion})


@dataclass(frozen=True)
class ContactSpec:
    """A soft contact: ``stiffness`` [N/m] and ``damping`` [N s/m] (a sponge pad)."""

    stiffness: float
    damping: float


@dataclass(frozen=True)
class WeldSpec:
    """How a tool is fixed to the flange: the constraint's ``max_force`` [N] and, if given, its ``erp``."""

    max_force: float = 2000.0
    erp: float | None = None


@dataclass(frozen=True)
class ToolSpec:
    """A tool welded to the arm's flange (beyond the F/T sensor, which measures every force on it).

    ``kind`` ``block`` (a bar of ``size`` (x, y, z) [m] in the TCP frame) or ``peg`` (a cylinder of ``radius``
    and ``length`` with a 45 deg ``chamfer`` at its tip, along the TCP z axis). ``mount`` [m]: how far beyond
    the TCP, along its z axis, the tool's face towards the flange lies (negative: behind the TCP); the tool
    extends from there away from the flange, to its :attr:`tip`. ``contact`` makes its surface soft; ``tare``
    zeroes the F/T sensor once the tool is mounted and the cell has settled.
    """

    name: str
    kind: str
    mount: float
    size: tuple[float, float, float] | None = None
    radius: float | None = None
    length: float | None = None
    chamfer: float = 0.0
    mass: float = 0.1
    friction: float = 0.3
    color: tuple[float, float, float, float] | None = None
    contact: ContactSpec | None = None
    weld: WeldSpec = WeldSpec()
    tare: bool = False

    @property
    def extent(self) -> float:
        """The tool's length along the TCP z axis [m]."""
        return float(self.size[2]) if self.kind == "block" else float(self.length)

    @property
    def tip(self) -> float:
        """How far beyond the TCP, along its z axis, the tool's working end lies [m] (a block's far face, a
        peg's tip)."""
        return self.mount + self.extent


@dataclass(frozen=True)
class PatchSpec:
    """A painted patch on the table (visual only, no collision): centre ``xy``, ``size`` (x, y) [m] in its
    frame turned ``yaw_deg``, ``color``."""

    name: str
    xy: tuple[float, float]
    size: tuple[float, float]
    yaw_deg: float = 0.0
    color: tuple[float, float, float, float] = (0.35, 0.75, 0.35, 1.0)


@dataclass(frozen=True)
class RegionSpec:
    """A rectangle of the table along the line ``start`` -> ``end`` (x, y) [m]: the points ``start + s u + w v``
    with ``u`` the unit vector towards ``end``, ``v`` it turned by +90 deg, ``s`` in ``along`` and ``w`` in
    ``across`` [m]."""

    start: tuple[float, float]
    end: tuple[float, float]
    along: tuple[float, float]
    across: tuple[float, float]

    def axes(self) -> tuple[np.ndarray, np.ndarray]:
        """(u, v): the unit vectors along and across, in the table plane."""
        d = np.subtract(self.end, self.start)
        u = np.array([*d / np.linalg.norm(d), 0.0])
        return u[:2], np.cross([0.0, 0.0, 1.0], u)[:2]


@dataclass(frozen=True)
class ScatterSpec:
    """``count`` cubes of side ``size`` [m] scattered in ``region``, at least ``min_gap`` [m] apart, each turned
    by a random yaw: drawn from the run's seed, so the same seed puts them in the same places. They are named
    ``NAME0``, ``NAME1``...; ``mass`` [kg], ``friction``, ``spinning_friction``, ``color``."""

    name: str
    count: int
    region: RegionSpec
    size: float = 0.02
    min_gap: float = 0.03
    mass: float = 0.01
    friction: float = 0.4
    spinning_friction: float = 0.001
    color: tuple[float, float, float, float] = (0.9, 0.08, 0.08, 1.0)


@dataclass(frozen=True)
class PhysicsSpec:
    """Physics settings of the simulated cell: constraint ``solver_iterations`` per step (stiffer welds and
    contacts, slower steps) and the ``joint_iterations`` (passes over the joints, motors and welds) in each;
    None: the robot's (:class:`~skilldsl.sim.robot.RobotConfig`)."""

    solver_iterations: int | None = None
    joint_iterations: int | None = None


@dataclass(frozen=True)
class ComponentSpec:
    """A component a plugin registers that the scene names (its ``scorer``): ``kind`` and its options."""

    kind: str
    options: dict[str, Any] = field(default_factory=dict, hash=False)

    def to_data(self) -> str | dict[str, Any]:
        return self.kind if not self.options else {"kind": self.kind, **self.options}

    @classmethod
    def from_data(cls, data: str | dict[str, Any]) -> ComponentSpec:
        if isinstance(data, str):
            return cls(data)
        options = dict(data)
        return cls(str(options.pop("kind")), options)
