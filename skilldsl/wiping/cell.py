"""The wiping cell: the simulated arm (the xArm6 unless ``arm`` says otherwise) with the wiper, small cubes
scattered on the table, a target zone.

:func:`make_cell` builds a :class:`~skilldsl.sim.PyBulletRobot` (empty table), welds the wiper to it, paints the
target zone of a :class:`~skilldsl.wiping.plan.WipePlan` on the table (a flat visual patch, no
collision) and scatters ``parts`` cubes over the rows' band, at least ``min_gap`` apart, deterministically
from ``seed``. The cubes are bright red so that perception (:mod:`skilldsl.wiping.perception`) can find
them in the wrist camera's images. :class:`WipingCell` is the episode's :class:`~skilldsl.sim.cell.Cell`: it
builds that robot, its scorer (:class:`PartsInZone`, ground truth) and its pushes.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from skilldsl.geometry import Pose
from skilldsl.wiping.disturbance import DisturbanceInjector
from skilldsl.wiping.plan import WipePlan
from skilldsl.wiping.tool import Wiper, WiperSpec

CUBE_SIZE = 0.02
CUBE_MASS = 0.01
CUBE_COLOR = (0.9, 0.08, 0.08, 1.0)
ZONE_COLOR = (0.35, 0.75, 0.35, 1.0)
#: The TCP pose a wiping episode starts in: the tool pointing down 19 cm over the table at (0.31, 0, 0), its bar
#: across +x (independent of the robot's home pose, which serves perception tasks). The robot file's ``wiping``
#: posture gives the joint angles (the xArm6's are where this pose comes from); without one the IK solves it
#: from home.
START_TCP = Pose([0.3133, 0.0, 0.1942], [1.0, 0.0, 0.0, 0.0])


@dataclass
class WipeCell:
    """A robot with its wiper, the cube bodies and the plan whose zone is painted on the table."""

    robot: object
    wiper: Wiper
    plan: WipePlan
    cubes: list[int] = field(default_factory=list)


class AreaTooSmall(ValueError):
    """The parts do not fit, ``min_gap`` apart, in the band the rows sweep."""


def scatter(plan: WipePlan, parts: int, rng: np.random.Generator, min_gap: float = 0.03,
            margin: float = 0.03) -> np.ndarray:
    """(parts, 2) cube positions [m] in the band swept by the rows, clear of the start and end lines."""
    start, _ = plan.row_points(0)
    length = float(np.linalg.norm(np.subtract(plan.end, plan.start)))
    width = (plan.rows - 1) * plan.spacing + 0.06
    points: list[np.ndarray] = []
    for _ in range(20000):
        if len(points) == parts:
            break
        s = rng.uniform(0.06, length - margin - CUBE_SIZE)
        w = rng.uniform(-0.03, width - 0.03)
        candidate = start[:2] + s * plan.direction[:2] + w * plan.lateral[:2]
        if all(np.linalg.norm(candidate - q) >= min_gap for q in points):
            points.append(candidate)
    if len(points) < parts:
        raise AreaTooSmall(f"cannot place {parts} parts {min_gap} m apart in the wiping area")
    return np.array(points)


def _zone_patch(world, plan: WipePlan, depth: float = 0.12) -> int:
    first, last = plan.row_points(0)[1], plan.row_points(plan.rows - 1)[1]
    width = (plan.rows - 1) * plan.spacing + 0.16
    centre = (first + last) / 2 + (plan.zone_margin + depth / 2) * plan.direction
    patch = world.box_shape([depth / 2, width / 2, 0.0005], ZONE_COLOR, collision=False)
    return world.add_body(patch, (centre + [0, 0, 0.0005]).tolist(), plan.orientation.tolist())


def add_cubes(world, positions: np.ndarray, yaw: np.ndarray) -> list[int]:
    """Cubes of :data:`CUBE_SIZE` resting on the table of ``world`` at ``positions`` (N, 2) with yaws [rad]."""
    shape = world.box_shape([CUBE_SIZE / 2] * 3, CUBE_COLOR)
    bodies = []
    for (x, y), a in zip(positions, yaw, strict=True):
        body = world.add_body(shape, [float(x), float(y), CUBE_SIZE / 2],
                              [0.0, 0.0, float(np.sin(a / 2)), float(np.cos(a / 2))], CUBE_MASS)
        world.set_dynamics(body, lateralFriction=0.4, spinningFriction=0.001)
        bodies.append(body)
    return bodies


def start_q(description) -> np.ndarray:
    """Joint angles [rad] of the arm ``description`` at the start of an episode (see :data:`START_TCP`)."""
    named = description.posture("wiping")
    if named is not None:
        return named
    from skilldsl.sim.kinematics import ArmKinematics

    kinematics = ArmKinematics(description=description)
    try:
        q, pos_err, _ = kinematics.ik(START_TCP, description.home_q)
    finally:
        kinematics.close()
    if pos_err > 1e-3:
        raise ValueError(f"arm {description.name}: the wiping start pose is out of reach ({pos_err * 1000:.1f} mm)")
    return q


def make_cell(plan: WipePlan, parts: int = 12, seed: int = 0, wiper: WiperSpec | None = None,
              robot_config=None, arm=None) -> WipeCell:
    """A fresh cell for ``plan`` with ``parts`` cubes (see the module docstring); deterministic per seed.
    ``arm``: a shipped name, robot file or description (default the xArm6)."""
    from skilldsl.sim import PyBulletRobot
    from skilldsl.sim.description import load_robot

    description = load_robot(arm)
    robot = PyBulletRobot(seed=seed, config=robot_config, q0=start_q(description), arm=description)
    tool = Wiper(robot, wiper)
    rng = np.random.default_rng([seed, 61])
    _zone_patch(robot.world, plan)
    positions = scatter(plan, parts, rng) if parts else np.zeros((0, 2))
    cubes = add_cubes(robot.world, positions, rng.uniform(-np.pi, np.pi, len(positions)))
    robot.advance(0.2)
    return WipeCell(robot, tool, plan, cubes)


class WipingCell:
    """The :class:`~skilldsl.sim.cell.Cell` of a wiping episode: ``plan``, ``parts`` cubes, ``seed``, ``arm`` (a
    shipped name, robot file or description; default the xArm6). It remembers the wiper and parts of each
    robot it built."""

    def __init__(self, plan: WipePlan, parts: int = 12, seed: int = 0, arm=None) -> None:
        self.plan, self.parts, self.seed, self.arm = plan, parts, seed, arm
        self._built: dict[int, WipeCell] = {}

    def build(self):
        cell = make_cell(self.plan, self.parts, self.seed, arm=self.arm)
        self._built[id(cell.robot)] = cell
        return cell.robot

    def scorer(self, robot) -> PartsInZone:
        return PartsInZone(robot, self._built[id(robot)].cubes, self.plan)

    def disturb(self, robot, disturbances) -> DisturbanceInjector:
        """Pushes on the wiper (:class:`~skilldsl.wiping.disturbance.Disturbance`), timed from now."""
        return DisturbanceInjector(robot, self._built[id(robot)].wiper.body, list(disturbances)).attach()


class PartsInZone:
    """Scores a wiping episode from GROUND TRUTH (:mod:`skilldsl.sim.scoring`): how many of the ``parts``
    (bodies) lie in the target zone of ``plan``. Control code uses perception instead."""

    def __init__(self, robot, parts: list[int], plan: WipePlan) -> None:
        self.robot, self.parts, self.plan = robot, parts, plan

    def positions(self) -> np.ndarray:
        """True part positions (N, 3) [m]."""
        from skilldsl.sim import scoring

        return scoring.body_positions(self.robot, self.parts)

    def count(self) -> int:
        return int(np.count_nonzero(self.plan.in_zone(self.positions()))) if self.parts else 0
