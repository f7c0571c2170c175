"""The planner's robot: a kinematic dry run whose every motion is checked as the simulated cell would.

:class:`PlanningRobot` is a :class:`~skilldsl.robot.kinematic.KinematicRobot` in the scene's tags that also
keeps the arm's joints: each trajectory it is given goes first through the cell's own safety check
(:func:`skilldsl.sim.safety.plan_motion`: shape, start, workspace, Cartesian speed, reach within the joint
limits by the cell's inverse kinematics, joint speeds; with a margin, :func:`planning_limits`) from the joints
the arm would have, then through the
collision world (:class:`skilldsl.sim.collision.CollisionWorld`: the table and the scene's objects, a held
object moving with the hand). A motion the cell would refuse is reported and then run anyway, kinematically,
so that what comes after it is planned too (as if it had worked).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from skilldsl.demos import Trajectory
from skilldsl.robot.base import MotionRefused
from skilldsl.robot.kinematic import KinematicRobot, KinematicState
from skilldsl.scenes.kinematic import kinematic_scene
from skilldsl.scenes.spec import SceneSpec
from skilldsl.sim.collision import CollisionWorld
from skilldsl.sim.description import RobotDescription
from skilldsl.sim.kinematics import ArmKinematics
from skilldsl.sim.safety import SafetyLimits, plan_motion

#: the dry run's control period [s]: coarser than a robot's (the motions are checked sample by sample on their
#: own grids; the tree only needs to see them end)
DRY_RUN_PERIOD = 0.1
#: how much of each cell limit the plan keeps in reserve: at run time the cell's tracking and perception move a
#: motion's start and goal by a millimetre or two (a tpgmm PICK that grazes the arm's reach passes or not with
#: them), so the plan warns of a motion that comes this close to a limit
IK_MARGIN = 0.5          # of the cell's IK tolerance
SPEED_MARGIN = 0.9       # of its TCP and joint speed limits
WORKSPACE_MARGIN = 0.005  # [m] inside its workspace box and outside its column around the base
#: where a finished motion may leave the arm (the simulated cell's settle tolerance): a skill's motion is also
#: planned from starts this far off
SETTLE_POSITION, SETTLE_ANGLE_DEG = 0.0015, 0.5
#: how far the cell's perception may see a tag from where it is (benchmarks/bench_cell_perception.py at its
#: 400x300 wrist images: at most 0.60 mm / 0.95 deg over the 32 tags of the study's and random scenes 0-11):
#: a skill's motion is also planned to goals this far off
PERCEPTION_POSITION, PERCEPTION_ANGLE_DEG = 0.0006, 1.0


def planning_limits(limits: SafetyLimits) -> SafetyLimits:
    """``limits`` with the plan's margins taken off (see :data:`IK_MARGIN`)."""
    inset = np.full(3, WORKSPACE_MARGIN)
    return dataclasses.replace(
        limits, ik_position_tol=limits.ik_position_tol * IK_MARGIN,
        ik_angle_tol_deg=limits.ik_angle_tol_deg * IK_MARGIN,
        max_linear_speed=limits.max_linear_speed * SPEED_MARGIN,
        max_angular_speed=limits.max_angular_speed * SPEED_MARGIN,
        joint_speed_fraction=limits.joint_speed_fraction * SPEED_MARGIN,
        workspace_min=tuple(np.add(limits.workspace_min, inset)),
        workspace_max=tuple(np.subtract(limits.workspace_max, inset)),
        min_radius=limits.min_radius + WORKSPACE_MARGIN)


@dataclass(frozen=True)
class Finding:
    """What one motion would meet: ``problem`` in a few words, ``at`` [s] from its start, ``detail``."""

    problem: str
    at: float | None = None
    detail: str | None = None
    note: str | None = None

    def describe(self) -> str:
        when = f" {self.at:.1f} s in" if self.at is not None else ""
        return f"{self.problem}{when}" + (f" ({self.detail})" if self.detail else "") + (
            f", {self.note}" if self.note else "")


@dataclass(frozen=True)
class PlannerState:
    """The dry run's robot (:class:`~skilldsl.robot.kinematic.KinematicState`) and the arm's joints [rad]."""

    robot: KinematicState
    q: np.ndarray


class PlanningRobot(KinematicRobot):
    """A dry run of ``description``'s arm in ``scene``; :attr:`findings` lists ``(who, Finding)`` per motion,
    ``who`` being whatever :attr:`mover` was when the motion was sent (the planner sets it to the leaf)."""

    def __init__(self, scene: SceneSpec, description: RobotDescription, limits: SafetyLimits | None = None):
        self.kinematics = ArmKinematics(description=description)
        home = self.kinematics.fk(description.home_q)
        markers = kinematic_scene(scene)
        super().__init__({**markers, "home": _pose_entry(home)}, control_period=DRY_RUN_PERIOD)
        self.description = description
        self.limits = planning_limits(limits or SafetyLimits())
        self.collisions = CollisionWorld(scene, description)
        self.q = np.asarray(description.home_q, dtype=float)
        self.mover = None
        self.findings: list[tuple[object, Finding]] = []
        self._marker_objects = {o.marker_id: o.name for o in scene.objects if o.marker_id is not None}
        self._holding: int | None = None
        self.motions_checked = 0

    def state(self) -> PlannerState:
        """The dry run's state and the arm's joints, to plan a branch from (:meth:`restore`)."""
        return PlannerState(super().state(), self.q.copy())

    def restore(self, state: PlannerState) -> None:
        super().restore(state.robot)
        self.q = state.q.copy()

    def execute(self, trajectory: Trajectory) -> None:
        self._follow_grasp()
        self.motions_checked += 1
        finding, plan = self._inspect(trajectory, self.q, self.tcp_pose())
        if finding is None and hasattr(self.mover, "generate_from"):
            finding = self._check_nearby_calls(trajectory)
        if finding is not None:
            self.findings.append((self.mover, finding))
        self.q = plan.q[-1] if plan is not None else self._joints_at(trajectory.goal)
        super().execute(trajectory)

    def _inspect(self, trajectory: Trajectory, q, tcp) -> tuple[Finding | None, object]:
        """What the cell would refuse of ``trajectory`` from joints ``q`` at ``tcp``, else what it would hit;
        and the joint plan when it is not refused."""
        try:
            plan = plan_motion(trajectory, self.kinematics, q, tcp, self.limits)
        except MotionRefused as refusal:
            return Finding(refusal.problem or str(refusal), refusal.at, refusal.detail), None
        collision = self.collisions.first_collision(plan, self.kinematics)
        if collision is not None:
            return Finding(f"{collision.part} hits {collision.other}", collision.at), plan
        return None, plan

    def _check_nearby_calls(self, trajectory: Trajectory) -> Finding | None:
        """The skill's motion from the starts the cell's tracking may leave it at (the settle tolerance off,
        along and about each axis) and to the goals its perception may see (:data:`PERCEPTION_POSITION` off):
        of each kind, the motion farthest from the planned one goes through the cell's checks too (what it
        would refuse; collisions are the nominal motion's). A learned model can be far more sensitive to its
        start and goal than tracking and perception are wrong (tpgmm's PICK, before its frames were multiplied
        per block: 1 mm and 0.5 deg of start moved its path 1 cm up, out of reach, and a goal 0.1 mm and 0.2
        deg off the true one was refused)."""
        start, goal = trajectory.start, self.mover.goal_pose
        starts = [(nearby, goal) for nearby in _nearby(start, SETTLE_POSITION, SETTLE_ANGLE_DEG)]
        goals = [(start, nearby) for nearby in _nearby(goal, PERCEPTION_POSITION, PERCEPTION_ANGLE_DEG)]
        for calls, where in ((starts, f"from a start {SETTLE_POSITION * 1000:g} mm / {SETTLE_ANGLE_DEG:g} deg "
                                      "off, where tracking may leave the arm"),
                             (goals, f"to a goal {PERCEPTION_POSITION * 1000:g} mm / {PERCEPTION_ANGLE_DEG:g} deg "
                                     "off, where perception may see it")):
            finding = self._check_farthest(trajectory, calls, where)
            if finding is not None:
                return finding
        return None

    def _check_farthest(self, trajectory: Trajectory, calls: list[tuple], where: str) -> Finding | None:
        """What the cell would refuse of the motion of ``calls`` (``(start, goal)`` pairs) farthest from
        ``trajectory``, with ``where`` and that distance said."""
        count = len(trajectory)
        worst, worst_gap = None, 0.0
        for start, goal in calls:
            moved = self.mover.generate_from(start, goal)
            n = min(len(moved), count)
            gap = float(np.max(np.linalg.norm(moved.position[:n] - trajectory.position[:n], axis=1)))
            if gap > worst_gap:
                worst, worst_gap = (start, moved), gap
        if worst is None:
            return None
        start, moved = worst
        try:       # what the cell would refuse (a collision is the nominal motion's to find: it has the clearance)
            plan_motion(moved, self.kinematics, self._joints_at(start), start, self.limits)
            return None
        except MotionRefused as refusal:
            finding = Finding(refusal.problem or str(refusal), refusal.at, refusal.detail)
        return dataclasses.replace(finding, note=f"{where} (which moves this path {worst_gap * 1000:.0f} mm)")

    def _joints_at(self, pose) -> np.ndarray:
        """The joints nearest ``pose`` from the current ones (after a refused motion: where it would end)."""
        q, _, _ = self.kinematics.ik(pose, self.q)
        return q

    def _follow_grasp(self) -> None:
        """Keep the collision world's held object the dry run's (grasped or released since the last motion)."""
        held = self.held_marker()
        if held == self._holding:
            return
        self._holding = held
        name = self._marker_objects.get(held) if held is not None else None
        self.collisions.hold(name, self.kinematics.fk(self.q) if name is not None else None)

    def close(self) -> None:
        self.collisions.close()
        self.kinematics.close()


def _nearby(pose, position: float, angle_deg: float) -> list:
    """``pose`` moved ``position`` [m] along and turned ``angle_deg`` about each world axis, both ways (6)."""
    return [pose.translated(position * axis, frame="world").rotated(axis, np.radians(angle_deg), frame="world")
            for axis in np.vstack([np.eye(3), -np.eye(3)])]


def _pose_entry(pose) -> dict:
    return {"position": pose.position.tolist(), "quaternion": pose.quaternion.tolist()}
