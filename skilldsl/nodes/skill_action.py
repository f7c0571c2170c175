"""The skill action: a learned skill run as a behaviour-tree leaf.

On ``initialise`` it resolves its goal (and optional start and per-call parameters) against perception, the
blackboard and the task parameters, generates a trajectory with the skill's encoder from the robot's current
pose, and starts it; ``update`` is RUNNING while the robot moves and SUCCESS/FAILURE from the robot's motion
state; halting it (``terminate(INVALID)``) stops the robot. A refused motion or an unresolved goal ("marker
'box' not visible") is a FAILURE with the reason in ``feedback_message``.

What the robot reports decides the outcome, not where the motion was sent: a motion that ends farther from the
goal than the skill's ``tolerance`` (skill.yaml, or per call ``tolerance = (5 mm, 3 deg)``) fails ("ended 32.0
mm / 4.1 deg from the goal, tolerance 5 mm / 3 deg"), and an unexpected contact above the skill's ``contact``
force (:mod:`skilldsl.perception.contact`) stops it and fails it.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from skilldsl.demos import Trajectory
from skilldsl.encoders.params import CONTACT_FORCE, GOAL_TOLERANCE, TEMPORAL_SCALE, scales_duration
from skilldsl.errors import UserError
from skilldsl.geometry import Pose
from skilldsl.hyperparameters import check
from skilldsl.nodes.context import Environment, Value
from skilldsl.nodes.primitives import MotionLeaf
from skilldsl.skills.binding import SkillBinding
from skilldsl.skills.settings import GoalTolerance

#: how far [m, deg] an explicit ``start`` may be from the TCP: a skill never jumps to its start
START_TOLERANCE = (0.02, 10.0)


class SkillAction(MotionLeaf):
    """Run skill ``binding`` towards ``goal`` (a pose expression); see the module docstring."""

    kind = "skill"

    def __init__(self, name: str, binding: SkillBinding, goal: Value, start: Value | None = None,
                 params: dict[str, Value] | None = None, source: str | None = None):
        super().__init__(name, source)
        self.binding = binding
        self.goal = goal
        self.start = start
        self.params = dict(params or {})
        self.trajectory = None
        self.goal_pose: Pose | None = None
        self.tolerance: GoalTolerance | None = None
        self.contact_limit: float | None = None
        self._generation: tuple = (None, None, {})

    def setup(self, **kwargs: Any) -> None:
        super().setup(**kwargs)
        self.binding.encoder()  # train or load before the first tick, so problems show before any motion

    def start_motion(self, env: Environment) -> None:
        robot = self.robot
        goal = self.goal(env)
        if not isinstance(goal, Pose):
            raise UserError(f"goal of skill {self.binding.name} is a {type(goal).__name__}, not a pose")
        tcp = robot.tcp_pose()
        start = tcp if self.start is None else self.start(env)
        if not isinstance(start, Pose):
            raise UserError(f"start of skill {self.binding.name} is a {type(start).__name__}, not a pose")
        gap, turn = start.distance_to(tcp)
        if gap > START_TOLERANCE[0] or turn > START_TOLERANCE[1]:
            raise UserError(f"start pose is {gap * 1000:.0f} mm / {turn:.0f} deg from the TCP "
                            f"(at most {START_TOLERANCE[0] * 1000:.0f} mm / {START_TOLERANCE[1]:.0f} deg)")
        params = {key: value(env) for key, value in {**self.binding.defaults, **self.params}.items()}
        encoder = self.binding.encoder()
        skill = self.binding.skill
        duration = params.pop("duration", None)
        duration = skill.duration if duration is None else duration
        dt = params.pop("dt", None)
        dt = skill.dt if dt is None else dt
        if "temporal_scale" in params and scales_duration(self.binding.encoder_name):
            scale = params.pop("temporal_scale")
            check("", TEMPORAL_SCALE, scale)
            duration = (duration or encoder.mean_duration_) * float(scale)
        self.tolerance = goal_tolerance(params.pop("tolerance", True), skill.tolerance)
        self.contact_limit = contact_force(params.pop("contact", True), skill.contact)
        self.goal_pose = goal
        self._generation = (duration, dt, params)
        self.trajectory = self.generate_from(start)
        robot.execute(self.trajectory)
        distance, angle = tcp.distance_to(goal)
        self.feedback_message = (f"{self.binding.name} to goal {distance * 1000:.0f} mm / {angle:.0f} deg away, "
                                 f"{self.trajectory.duration:.2f} s")

    def generate_from(self, start: Pose, goal: Pose | None = None) -> Trajectory:
        """This call's motion from ``start`` to ``goal`` (default its own): the duration, dt and per-call
        parameters as resolved when it started (a planner tries starts and goals near the real ones)."""
        duration, dt, params = self._generation
        goal = self.goal_pose if goal is None else goal
        return self.binding.encoder().generate(start, goal, duration, dt, **params)

    def while_moving(self) -> str | None:
        """An unexpected contact above the skill's limit stops the motion."""
        if self.contact_limit is None:
            return None
        monitor = self.context.contact()
        force = monitor.read()
        if force <= self.contact_limit:
            return None
        return (f"unexpected contact: {force:.1f} N at the wrist {monitor.peak_time:.1f} s in "
                f"(limit {self.contact_limit:g} N)")

    def on_arrival(self) -> str | None:
        """The motion ended, but farther from the goal than the tolerance: the skill did not do its job."""
        if self.tolerance is None:
            return None
        distance, angle = self.robot.tcp_pose().distance_to(self.goal_pose)
        if distance <= self.tolerance.position and angle <= self.tolerance.angle_deg:
            return None
        return (f"ended {distance * 1000:.1f} mm / {angle:.1f} deg from the goal, tolerance "
                f"{self.tolerance.describe()}")

    def success_message(self) -> str:
        distance, angle = self.robot.tcp_pose().distance_to(self.goal_pose)
        return f"reached the goal to {distance * 1000:.1f} mm / {angle:.1f} deg in {self.trajectory.duration:.2f} s"


def goal_tolerance(value, default: GoalTolerance | None) -> GoalTolerance | None:
    """A call's ``tolerance``: (position [m], angle [rad]), false (none) or true (the skill's ``default``)."""
    if value is True:
        return default
    if value is False:
        return None
    value = tuple(np.asarray(value, dtype=float).ravel()) if isinstance(value, np.ndarray | list | tuple) else value
    check("", GOAL_TOLERANCE, value)
    return GoalTolerance(float(value[0]), float(np.degrees(value[1])))


def contact_force(value, default: float | None) -> float | None:
    """A call's ``contact``: a force [N], false (no contact check) or true (the skill's ``default``)."""
    if value is True:
        return default
    if value is False:
        return None
    check("", CONTACT_FORCE, value)
    return float(value)
