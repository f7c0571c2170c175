"""The virtual teacher demonstrating a skill from its teaching file (:mod:`skilldsl.teaching.file`) in the cell.

Each demonstration happens in a cell of its own (the teaching file's scene; ``random``: a random POUR_DRINK scene
with a seed of its own, so no demonstration shares a scene with an evaluation). Like a person guiding the arm,
the teacher knows where the objects really are (the teacher is not control code: ground truth is allowed here,
through :mod:`skilldsl.sim.scoring`): it draws the file's ``vary`` numbers, runs the unrecorded ``setup``, then
plans the recorded motion (:func:`skilldsl.teaching.path.staged_motion`) and records what the robot did at 50 Hz
(:func:`skilldsl.teaching.teacher.record`), with the gripper channel it commanded. A demonstration that failed
one of the file's ``success`` checks is thrown away and made again in a new scene, as a person would.

A demonstration is a pure function of (teaching file, seed, index, arm): attempt ``k`` of demonstration ``i``
with seed ``s`` draws from ``numpy.random.default_rng([s, stream, i, k])``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from skilldsl.demos import Trajectory
from skilldsl.errors import UserError
from skilldsl.geometry import Pose
from skilldsl.lang.evaluate import evaluate
from skilldsl.teaching.file import GripperStep, Move, PauseStage, Teaching, Wait
from skilldsl.teaching.motion import via_point_motion
from skilldsl.teaching.path import Pause, between, staged_motion
from skilldsl.teaching.teacher import record

#: Seeds of teaching scenes (far from those of the evaluation campaigns).
TEACHING_SEED_OFFSET = 900_000
#: what the gripper does at a pause or the dwell: closing (True), opening (False), keeping (None)
CLOSING = {"close": True, "open": False, "hold": None}


@dataclass(frozen=True)
class Demonstration:
    """One recorded demonstration and where it was made: ``scene`` name, ``start`` and ``goal`` TCP poses,
    the number of ``attempts`` the teacher needed and what the last one achieved (``outcome``)."""

    skill: str
    trajectory: Trajectory
    scene: str
    start: Pose
    goal: Pose
    attempts: int
    outcome: str


class DemonstrationFailed(RuntimeError):
    """The teacher could not demonstrate a skill successfully in the allowed number of attempts."""


def teaching_scene(teaching: Teaching, seed: int, index: int, attempt: int = 0, particles: int | None = None):
    """The scene of attempt ``attempt`` of demonstration ``index``: a random scene of its own seed, or a variant
    of the file's scene (its objects moved as the scene's ``variation`` says, drawn from the same seed)."""
    from skilldsl.scenes.load import load_scene
    from skilldsl.scenes.study import DEFAULT_PARTICLES, random_scene
    from skilldsl.scenes.variation import varied

    scene_seed = TEACHING_SEED_OFFSET + 10_000 * teaching.stream + 100 * seed + 10 * index + attempt
    if teaching.scene == "random":
        return random_scene(scene_seed, particles=DEFAULT_PARTICLES if particles is None else particles)
    return varied(load_scene(teaching.scene_path(), "pybullet"), scene_seed, particles)


def demonstrate(teaching: Teaching, seed: int = 0, index: int = 0, particles: int | None = None,
                arm=None) -> Demonstration:
    """Demonstration ``index`` of the skill ``teaching`` teaches, by the teacher of ``seed``.

    ``arm``: the simulated arm (a shipped name, robot file or description; default the xArm6). Raises
    :class:`DemonstrationFailed` when ``teaching.attempts`` scenes in a row gave no successful demonstration.
    """
    from skilldsl.robot import MotionRefused
    from skilldsl.sim import PyBulletRobot

    reasons = []
    for attempt in range(teaching.attempts):
        rng = np.random.default_rng([seed, teaching.stream, index, attempt])
        drawn = {name: distribution.draw(rng) for name, distribution in teaching.vary.items()}
        spec = teaching_scene(teaching, seed, index, attempt, particles)
        with PyBulletRobot(spec, seed=seed * 1000 + index, arm=arm) as robot:
            lesson = _Lesson(teaching, robot, drawn, rng)
            try:
                demo, goal, failure = lesson.give()
            except (DemonstrationFailed, MotionRefused) as error:
                reasons.append(str(error))
                continue
        if not failure:
            return Demonstration(teaching.skill, demo, spec.name, demo.start, goal, attempt + 1, "ok")
        reasons.append(failure)
    raise DemonstrationFailed(f"{teaching.skill}: no successful demonstration in {teaching.attempts} attempts: "
                              + "; ".join(reasons))


class TeachingEnvironment:
    """What a teaching file's expressions read (the contract of :func:`skilldsl.lang.evaluate.evaluate`): the
    drawn numbers, the parameters (each evaluated where first used, then fixed), tags and objects where they
    truly are, the TCP."""

    def __init__(self, teaching: Teaching, robot, drawn: dict[str, float]):
        self.teaching, self.robot = teaching, robot
        self.values: dict = {"home": robot.home_pose, **drawn}
        self._pending = dict(teaching.params)

    def param(self, name: str):
        if name in self.values:
            return self.values[name]
        if name in self._pending:
            self.values[name] = evaluate(self._pending.pop(name), self)
            return self.values[name]
        if name == "start":
            raise UserError("'start' (the TCP when the recording starts) is not known before the recording "
                            "(in the setup)", self.teaching.path)
        raise KeyError(name)

    def marker_pose(self, name: str) -> Pose:
        from skilldsl.sim import scoring

        if name in self.teaching.markers:
            pose = scoring.true_marker_pose(self.robot, self.teaching.markers[name])
            if pose is None:
                raise UserError(f"marker '{name}': the scene has no tag {self.teaching.markers[name]}",
                                self.teaching.path)
            return pose
        return scoring.object_pose(self.robot, name)

    def tcp_pose(self) -> Pose:
        return self.robot.tcp_pose()

    def holding(self) -> bool:
        return bool(self.robot.holding())

    def force(self) -> np.ndarray:
        return np.asarray(self.robot.force(), dtype=float)

    def torque(self) -> np.ndarray:
        return self.robot.wrench()[3:]


class _Lesson:
    """One attempt at a demonstration, in one cell."""

    def __init__(self, teaching: Teaching, robot, drawn: dict[str, float], rng: np.random.Generator):
        self.teaching, self.robot, self.rng = teaching, robot, rng
        self.env = TeachingEnvironment(teaching, robot, drawn)
        self.gripper = 1.0      # the teacher's last gripper command: the cell starts with the gripper open
        self.in_hand: dict[str, Pose] = {}

    def give(self) -> tuple[Trajectory, Pose, str]:
        """(recording, goal, why it failed or "")."""
        for step in self.teaching.setup:
            self.run_step(step)
        self.env.values["start"] = start = self.robot.tcp_pose()
        self.in_hand = {name: start.inverse() * self._truth(name) for name in self.teaching.objects}
        plan, goal = self.plan()
        demo = record(self.robot, plan, gripper="command")
        self.gripper = float(plan.gripper[-1])
        for step in self.teaching.after:
            self.run_step(step)
        for check in self.teaching.success:
            failure = self.judge(check)
            if failure:
                return demo, goal, failure
        return demo, goal, ""

    # -- evaluation -----------------------------------------------------------------------------------------
    def value(self, expr):
        try:
            return evaluate(expr, self.env)
        except (ArithmeticError, ValueError) as error:
            span = expr.span
            raise UserError(f"cannot evaluate: {error}", span.path, span.line, span.column) from None

    def number(self, expr, default: float = 0.0) -> float:
        return default if expr is None else float(self.value(expr))

    def pose(self, keyframe) -> Pose:
        if not hasattr(keyframe, "first"):
            return self.value(keyframe)
        at = self.number(keyframe.at, 0.5)
        turn = None if keyframe.turn is None else self.number(keyframe.turn)
        return between(self.pose(keyframe.first), self.pose(keyframe.second), at, turn,
                       self.number(keyframe.bow), self.number(keyframe.lift))

    # -- the recorded motion --------------------------------------------------------------------------------
    def plan(self) -> tuple[Trajectory, Pose]:
        teaching = self.teaching
        duration = self.number(teaching.duration)
        dwell = self.number(teaching.dwell)
        stages = [Pause(self.number(s.seconds), CLOSING[s.gripper]) if isinstance(s, PauseStage)
                  else [self.pose(k) for k in s.keyframes] for s in teaching.stages]
        pauses = sum(s.seconds for s in stages if isinstance(s, Pause))
        moving = duration - dwell - pauses
        if moving <= 0:
            raise UserError(f"the dwell ({dwell:g} s) and the pauses ({pauses:g} s) leave no time to move in the "
                            f"duration ({duration:g} s)", teaching.path)
        plan = staged_motion(stages, self._shares(), moving, dwell, self.gripper, CLOSING[teaching.dwell_gripper],
                             teaching.wobble_m, float(np.degrees(teaching.wobble_rad)), self.rng)
        return plan, next(s for s in reversed(stages) if not isinstance(s, Pause))[-1]

    def _shares(self) -> list[float]:
        given = [None if s.share is None else self.number(s.share) for s in self.teaching.stages
                 if not isinstance(s, PauseStage)]
        left = 1.0 - sum(s for s in given if s is not None)
        unset = sum(s is None for s in given)
        if any(s is not None and s <= 0 for s in given) or left < -1e-9 or (unset and left <= 0):
            raise UserError(f"the stages' shares {given} must be positive and add up to 1", self.teaching.path)
        return [left / unset if s is None else s for s in given]

    # -- unrecorded steps -----------------------------------------------------------------------------------
    def run_step(self, step) -> None:
        from skilldsl.robot import MotionStatus

        robot = self.robot
        if isinstance(step, GripperStep):
            robot.set_gripper(step.opening)
            self.gripper = step.opening
        elif isinstance(step, Wait):
            robot.advance(self.number(step.seconds))
            return
        elif isinstance(step, Move):
            poses = [self.value(e) for e in step.poses]
            poses[-1] = self._spread(poses[-1], step)
            motion = via_point_motion([robot.tcp_pose(), *poses], self.number(step.duration),
                                      gripper=(self.gripper, self.gripper))
            robot.execute(motion)
        while robot.motion().status is MotionStatus.RUNNING:
            robot.advance(robot.control_period)
        if isinstance(step, Move) and robot.motion().status is not MotionStatus.SUCCEEDED:
            raise DemonstrationFailed(f"setup motion failed: {robot.motion().message}")

    def _spread(self, target: Pose, step: Move) -> Pose:
        if step.spread_m is not None:
            target = target.translated(self.rng.uniform(-1.0, 1.0, 3) * step.spread_m, frame="world")
        if step.spread_yaw is not None:
            yaw = self.rng.uniform(-step.spread_yaw, step.spread_yaw)
            target = target.rotated([0.0, 0.0, 1.0], yaw, frame="world")
        return target

    # -- judging --------------------------------------------------------------------------------------------
    def _truth(self, name: str) -> Pose:
        from skilldsl.sim import scoring

        return scoring.object_pose(self.robot, name)

    def judge(self, check) -> str:
        """Why ``check`` failed, or ""."""
        from skilldsl.sim import scoring

        robot = self.robot
        if check.kind == "lifted":
            ok = scoring.lifted_between_fingers(robot, check.subject)
            return "" if ok else f"the {check.subject} was not lifted between the fingers"
        if check.kind == "upright":
            tilt = scoring.tilt_deg(self._truth(check.subject))
            limit = np.degrees(check.within) if check.within is not None else scoring.PLACE_ANGLE_TOL_DEG
            return "" if tilt <= limit else f"the {check.subject} is tilted {tilt:.1f} deg (at most {limit:g})"
        if check.kind == "reached":
            distance, _ = robot.tcp_pose().distance_to(self.value(check.pose))
            limit = check.within if check.within is not None else scoring.PLACE_POSITION_TOL_M
            return "" if distance <= limit else f"the TCP is {distance * 100:.1f} cm from the pose (at most " \
                                                f"{limit * 100:g} cm)"
        if check.kind == "placed":
            target = self.value(check.pose) * self.in_hand[check.subject]
            placed, why = scoring.placed(robot, check.subject, target)
            return "" if placed else why
        if check.kind == "stacked":
            stacked, why = scoring.resting_on(robot, check.subject, check.other)
            return "" if stacked else why
        fraction = scoring.fraction_in_box(robot, check.other, check.subject)
        if fraction < scoring.POUR_SUCCESS_FRACTION:
            return f"only {fraction:.0%} of the particles in the {check.other}"
        return ""
