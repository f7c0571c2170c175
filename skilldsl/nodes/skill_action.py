"""The skill action: a learned skill run as a behaviour-tree leaf.

On ``initialise`` it resolves its goal (and optional start and per-call parameters) against perception, the
blackboard and the task parameters, generates a trajectory with the skill's encoder from the robot's current
pose, and starts it; ``update`` is RUNNING while the robot moves and SUCCESS/FAILURE from the robot's motion
state; halting it (``terminate(INVALID)``) stops the robot. A refused motion or an unresolved goal ("marker
'box' not visible") is a FAILURE with the reason in ``feedback_message``.
"""

from __future__ import annotations

from typing import Any

from skilldsl.encoders.params import TEMPORAL_SCALE, scales_duration
from skilldsl.errors import UserError
from skilldsl.geometry import Pose
from skilldsl.hyperparameters import check
from skilldsl.nodes.context import Environment, Value
from skilldsl.nodes.primitives import MotionLeaf
from skilldsl.skills.binding import SkillBinding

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
        self.goal_pose = goal
        self.trajectory = encoder.generate(start, goal, duration, dt, **params)
        robot.execute(self.trajectory)
        distance, angle = tcp.distance_to(goal)
        self.feedback_message = (f"{self.binding.name} to goal {distance * 1000:.0f} mm / {angle:.0f} deg away, "
                                 f"{self.trajectory.duration:.2f} s")

    def success_message(self) -> str:
        distance, angle = self.robot.tcp_pose().distance_to(self.goal_pose)
        return f"reached the goal to {distance * 1000:.1f} mm / {angle:.1f} deg in {self.trajectory.duration:.2f} s"
