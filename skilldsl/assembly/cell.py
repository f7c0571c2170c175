"""The peg-in-ring cell: the simulated arm (the xArm6 unless ``arm`` says otherwise) with a peg on its flange and
a ring on the table.

:class:`PegRingRobot` is a :class:`~skilldsl.sim.PyBulletRobot` (so every tree leaf and the runtime work on it
unchanged) built for one episode: the ring at its true centre, the peg mounted on the gripper base, and the
arm placed with the peg tip ``approach_clearance`` above the ring top, straight above ``start_xy`` (the
experimenter's start position of the paper's experiment B). Its wrench is tared once at rest in free air
(the peg's own weight is not a contact), as one zeroes a real F/T sensor after mounting a tool.

The physics engine runs :data:`SOLVER_ITERATIONS` constraint iterations per step in this cell (the default
20 leave the welded peg and the arm millimetres of give under contact, as large as the clearance itself),
each with one pass over the joints, motors and welds: the POUR cell's four inner passes
(:class:`~skilldsl.sim.robot.RobotConfig`) make the arm stiffer than the insertion search was tuned on.

:class:`PegRingCell` is the episode's :class:`~skilldsl.sim.cell.Cell`: it builds the robot and the scorer
(:class:`PegInRing`), which alone knows the true ring centre (ground truth for scoring; the tree never sees it).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from skilldsl.assembly.objects import PegShape, RingShape, make_ring, mount_peg
from skilldsl.errors import UserError
from skilldsl.geometry import Pose
from skilldsl.sim.robot import PyBulletRobot, RobotConfig

SOLVER_ITERATIONS = 150
#: TCP orientation with the tool axis pointing straight down (180 deg about x), xyzw
TOOL_DOWN = np.array([1.0, 0.0, 0.0, 0.0])
#: where the experiment puts the ring [m]
RING_XY = (0.40, 0.0)
#: the robot file's posture that seeds the IK of the start pose (fixed there, not the home, which may move, so that
#: the arm's posture over the ring, hence every episode, stays the same); without one the IK starts from home
IK_SEED_POSTURE = "peg_ring"


@dataclass(frozen=True)
class PegRingGeometry:
    """Heights [m] of the TCP that the task and the experiment use, from the shapes.

    ``approach_clearance``: peg tip above the ring top before an insertion; ``inserted_depth``: how far below
    the ring top the tip must get for the peg to count as inserted; the insertion moves the tip
    ``bottom_overtravel`` below the table so that a successful insertion ends in contact with the table
    inside the ring (the success wrench f_d).
    """

    peg: PegShape = PegShape()
    ring: RingShape = RingShape()
    approach_clearance: float = 0.003
    inserted_depth: float = 0.010
    bottom_overtravel: float = 0.001

    @property
    def approach_z(self) -> float:
        """TCP height before an insertion."""
        return self.ring.height + self.approach_clearance + self.peg.tip_in_tcp

    @property
    def inserted_z(self) -> float:
        """TCP height below which the peg is in the ring."""
        return self.ring.height - self.inserted_depth + self.peg.tip_in_tcp

    @property
    def insert_depth(self) -> float:
        """Descent [m] of one insertion from the approach height."""
        return self.ring.height + self.approach_clearance + self.bottom_overtravel

    def tcp_above(self, xy, z: float | None = None) -> Pose:
        """TCP pose, tool down, above table point ``xy`` at height ``z`` (default: the approach height)."""
        return Pose([float(xy[0]), float(xy[1]), self.approach_z if z is None else z], TOOL_DOWN)


class PegRingRobot(PyBulletRobot):
    """The cell of one peg-in-ring episode (see the module docstring).

    ``ring_xy``: where the ring is built [m] (kept by the cell and its scorer, not by the robot);
    ``start_xy``: the table point the peg starts above [m]; ``seed`` drives the sensor noise; ``arm``: a
    shipped name, robot file or description (default the xArm6).
    """

    def __init__(self, start_xy, ring_xy=RING_XY, seed: int = 0, geometry: PegRingGeometry = PegRingGeometry(),
                 config: RobotConfig | None = None, gui: bool = False, arm=None) -> None:
        super().__init__(scene=None, seed=seed, config=config, gui=gui, arm=arm)
        self.geometry = geometry
        self.world.set_solver_iterations(SOLVER_ITERATIONS)
        start = geometry.tcp_above(start_xy)
        seed_q = self.description.posture(IK_SEED_POSTURE)
        q, pos_err, _ = self.kinematics.ik(start, self.description.home_q if seed_q is None else seed_q)
        if pos_err > 1e-4:
            raise ValueError(f"start pose {start.position} unreachable ({pos_err * 1000:.2f} mm)")
        self.arm.reset(q)
        self.ring_bodies = make_ring(self.world, np.asarray(ring_xy, dtype=float), geometry.ring)
        self.peg_body = mount_peg(self.world, self.arm.body, self.arm.joints.flange_link, self.arm.tcp_pose(),
                                  geometry.peg)
        self._settle(0.2)
        self._reset_motion_state()
        self.tare = np.mean([self.wrench_sensor.read_noiseless() for _ in range(5)], axis=0)

    def wrench(self) -> np.ndarray:
        """Tared external wrench [Fx, Fy, Fz, Tx, Ty, Tz] (N, N m), base frame, about the flange, with noise."""
        return self.wrench_sensor.read() - self.tare


@dataclass(frozen=True)
class PegRingCell:
    """The :class:`~skilldsl.sim.cell.Cell` of one peg-in-ring episode: the peg starts above ``start_xy``,
    the ring stands at ``ring_xy`` [m]; ``seed`` drives the sensor noise; ``arm`` is the robot (default the
    xArm6)."""

    start_xy: tuple
    ring_xy: tuple = RING_XY
    seed: int = 0
    geometry: PegRingGeometry = PegRingGeometry()
    arm: Any = None

    def build(self) -> PegRingRobot:
        return PegRingRobot(self.start_xy, self.ring_xy, seed=self.seed, geometry=self.geometry, arm=self.arm)

    def scorer(self, robot: PegRingRobot) -> PegInRing:
        return PegInRing(robot, self.ring_xy, self.geometry)

    def disturb(self, robot: PegRingRobot, disturbances) -> None:
        """Refuses any: the experiment pushes nothing."""
        if disturbances:
            raise UserError("--disturb: the peg-in-ring cell injects no disturbances")


class PegInRing:
    """Scores a peg-in-ring episode from GROUND TRUTH, the true ring centre, which the tree never sees."""

    def __init__(self, robot: PegRingRobot, ring_xy, geometry: PegRingGeometry) -> None:
        self.robot, self.geometry = robot, geometry
        self.ring_xy = np.asarray(ring_xy, dtype=float)

    def peg_offset(self) -> np.ndarray:
        """True (x, y) offset [m] of the peg axis from the ring centre."""
        return self.robot.tcp_pose().position[:2] - self.ring_xy

    def peg_inserted(self) -> bool:
        """The tip is at least ``inserted_depth`` below the ring top, inside the hole."""
        inside = np.linalg.norm(self.peg_offset()) < self.geometry.ring.inner_radius - self.geometry.peg.radius + 1e-4
        return bool(inside and self.robot.tcp_pose().position[2] < self.geometry.inserted_z + 1e-4)
