"""The skill action: a learned skill run as a behaviour-tree leaf.

On ``initialise`` it resolves its goal (and optional start and per-call parameters) against perception, the
blackboard and the task parameters, generates a trajectory with the skill's encoder from the robot's current
pose, and starts it; ``update`` is RUNNING while the robot moves and SUCCESS/FAILURE from the robot's motion
state; halting it (``terminate(INVALID)``) stops the robot. A refused motion or an unresolved goal ("marker
'box' not visible") is a FAILURE with the reason in ``feedback_message``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from skilldsl.encoders import Encoder
from skilldsl.errors import UserError
from skilldsl.geometry import Pose
from skilldsl.nodes.context import Environment, Value
from skilldsl.nodes.primitives import MotionLeaf

#: how far [m, deg] an explicit ``start`` may be from the TCP: a skill never jumps to its start
START_TOLERANCE = (0.02, 10.0)


@dataclass
class SkillBinding:
    """A skill declared by a task: its folder, encoder, hyperparameter overrides and default per-call
    parameters. The encoder is trained on first use and cached in the skill folder (:mod:`skilldsl.skills.folder`)."""

    name: str
    folder: Path
    encoder_name: str | None = None
    hyperparameters: dict[str, Any] = field(default_factory=dict)
    defaults: dict[str, Value] = field(default_factory=dict)
    _skill: Any = field(default=None, repr=False)
    _encoder: Encoder | None = field(default=None, repr=False)

    @property
    def skill(self):
        if self._skill is None:
            from skilldsl.skills.folder import Skill  # heavy imports (encoders) only when a skill is used

            self._skill = Skill.load(self.folder)
        return self._skill

    def needs_training(self) -> bool:
        """Whether the first use will train the model (none cached, or one older than the demonstrations);
        an up-to-date model is loaded now."""
        if self._encoder is not None:
            return False
        from skilldsl.errors import ModelError, SkillError

        try:
            self._encoder = self.skill.encoder(self.encoder_name, self.hyperparameters or None,
                                               train_if_missing=False)
        except (SkillError, ModelError):  # missing, stale or unusable: the first use trains it
            return True
        return False

    def encoder(self) -> Encoder:
        """The fitted encoder (trains and saves it when the cached model is missing or stale)."""
        if self._encoder is None:
            self._encoder = self.skill.encoder(self.encoder_name, self.hyperparameters or None)
        return self._encoder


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
        scale = params.get("temporal_scale")
        if scale is not None and "temporal_scale" not in encoder.generate_params:
            params.pop("temporal_scale")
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
