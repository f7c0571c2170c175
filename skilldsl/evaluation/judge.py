"""Ground-truth scoring of skill runs on the PyBullet cell, FOR EVALUATION ONLY.

:class:`Judge` watches one episode from the outside: it reads the simulator's true object, tag and particle poses
through :mod:`skilldsl.sim.scoring` (the only reader of ground truth), which control code never imports. It scores
each skill run when the runtime reports that the leaf ended:

- PICK: the leaf succeeded, no arm collision while it ran, the container is between both fingers (or in
  the grasp weld) at its end, and -- once the arm has since risen 2 cm -- it was lifted off the table
  between the fingers (:func:`~skilldsl.sim.scoring.lifted_between_fingers`). If nothing lifted it before
  the episode ended, the grasp at the end of PICK is the verdict (``lift_checked: false``).
- PLACE: the leaf succeeded, no collision, and the TCP is within 1.5 cm / 10 deg of the *true* goal (the
  skill's goal expression evaluated on ground-truth tag poses). Holding the container (PLACE_TO_ALIGN), it
  must be upright (tilt <= 10 deg); released, it must stand within 1.5 cm / 10 deg of where the grasp
  recorded at PICK would have put it (:func:`~skilldsl.sim.scoring.placed`).
- POUR: the leaf succeeded, no collision, and at least 80% of the particles are in the box once they have
  settled (scored when the episode ends).

It also records what perception got wrong: every marker estimate is compared with the tag's true pose at
the same instant (position [mm], angle [deg]), and the goal a skill was given with the true goal.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from skilldsl.geometry import Pose
from skilldsl.robot.base import MarkerObservation
from skilldsl.sim import scoring

#: TCP-to-true-goal tolerance of PLACE [m, deg] (the study's placement tolerance)
PLACE_TOLERANCE = (scoring.PLACE_POSITION_TOL_M, scoring.PLACE_ANGLE_TOL_DEG)
#: rise of the TCP [m] after PICK that makes the lift check apply
LIFT_RISE_M = 0.02
SKILL_KINDS = ("pick", "place", "pour")


def skill_kind(name: str) -> str:
    """``pick``, ``place`` or ``pour`` by the skill's name (``place_to_align`` is a place), else ``other``."""
    lowered = name.lower()
    return next((kind for kind in SKILL_KINDS if kind in lowered), "other")


@dataclass
class SkillRun:
    """One run of a skill leaf, scored. Times are robot-clock seconds from the episode's start."""

    skill: str
    kind: str
    node: str
    status: str                       # the tree's verdict: SUCCESS, FAILURE or HALTED
    message: str
    start: float
    end: float
    success: bool = False             # the ground-truth verdict
    reason: str = ""
    goal_error_mm: float | None = None    # perceived goal vs goal from true tag poses
    goal_error_deg: float | None = None
    tcp_error_mm: float | None = None     # final TCP vs true goal
    tcp_error_deg: float | None = None
    collisions: list[str] = field(default_factory=list)
    details: dict[str, Any] = field(default_factory=dict)
    trajectory: list[list[float]] | None = None   # generated TCP positions [m], subsampled

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


class PerceptionLog:
    """Wraps ``robot.observe_markers`` to compare every estimate with the truth at that instant."""

    def __init__(self, robot):
        self.robot = robot
        self.errors: list[tuple[int, float, float]] = []     # (marker id, mm, deg)
        self.calls = 0
        self.empty_calls = 0
        original = robot.observe_markers

        def observe() -> dict[int, MarkerObservation]:
            seen = original()
            self.record(seen)
            return seen

        robot.observe_markers = observe   # instrumentation of this instance only

    def record(self, seen: dict[int, MarkerObservation]) -> None:
        self.calls += 1
        self.empty_calls += not seen
        for marker_id, observation in seen.items():
            truth = scoring.true_marker_pose(self.robot, marker_id)
            if truth is None:
                continue   # a detection of a tag that is not in the scene: a false positive
            distance, angle = observation.pose.distance_to(truth)
            self.errors.append((int(marker_id), distance * 1000.0, angle))

    def summary(self) -> dict[str, Any]:
        """Mean and max position [mm] and angle [deg] errors over all estimates, and the look counts."""
        result: dict[str, Any] = {"observations": self.calls, "empty_observations": self.empty_calls,
                                  "estimates": len(self.errors)}
        if self.errors:
            mm = np.array([e[1] for e in self.errors])
            deg = np.array([e[2] for e in self.errors])
            result.update(position_mm_mean=round(float(mm.mean()), 3), position_mm_max=round(float(mm.max()), 3),
                          angle_deg_mean=round(float(deg.mean()), 3), angle_deg_max=round(float(deg.max()), 3))
        return result


class Judge:
    """Scores the skill runs of one episode on ``robot`` (a PyBulletRobot); see the module docstring.

    ``container`` and ``box`` are the scene's object names; ``params`` and ``marker_ids`` those of the
    compiled task (to evaluate goal expressions on true tag poses).
    """

    def __init__(self, robot, params: dict[str, Any], marker_ids: dict[str, int], container: str = "container",
                 box: str = "drop_box"):
        self.robot = robot
        self.container = container
        self.box = box
        self.params = params
        self.marker_ids = marker_ids
        self.collisions = scoring.CollisionMonitor.attach(robot)
        self.perception = PerceptionLog(robot)
        self.runs: list[SkillRun] = []
        self.t0 = robot.time
        self._object_in_tcp: Pose | None = None
        self._pending_pick: SkillRun | None = None
        self._pick_height = 0.0
        self._max_rise = 0.0
        self._lifted = False
        self._pour_runs: list[SkillRun] = []
        self._last_trajectory = None
        robot.add_step_callback(self._watch)

    # -- continuous monitoring -------------------------------------------------------------------------
    def _watch(self, robot) -> None:
        if self._pending_pick is None:
            return
        self._max_rise = max(self._max_rise, robot.tcp_pose().position[2] - self._pick_height)
        if not self._lifted and scoring.lifted_between_fingers(robot, self.container):
            self._lifted = True

    # -- helpers ---------------------------------------------------------------------------------------
    def _grasped(self) -> bool:
        return scoring.grasped(self.robot, self.container)

    def true_goal(self, node) -> Pose | None:
        """``node``'s goal expression evaluated with every tag at its true pose (None if it cannot be)."""
        from skilldsl.nodes.context import RunContext

        context = RunContext(scoring.TruthRobot(self.robot), params=dict(self.params), marker_ids=dict(self.marker_ids))
        try:
            goal = node.goal(context.environment())
        except Exception:  # noqa: BLE001 - a goal that needs something the truth view lacks: no verdict
            return None
        return goal if isinstance(goal, Pose) else None

    def _collisions_between(self, start: float, end: float) -> list[str]:
        return [f"{c.link} hit {c.other} at {c.time - self.t0:.2f} s" for c in self.collisions.collisions
                if start - 1e-9 <= c.time - self.t0 <= end + 1e-9]

    def _trajectory_of(self, node) -> list[list[float]] | None:
        trajectory = getattr(node, "trajectory", None)
        if trajectory is None or trajectory is self._last_trajectory:
            return None
        self._last_trajectory = trajectory
        step = max(1, len(trajectory.t) // 100)
        return np.round(trajectory.position[::step], 4).tolist()

    # -- scoring ---------------------------------------------------------------------------------------
    def skill_ended(self, node, outcome) -> SkillRun:
        """Score the run of skill leaf ``node`` that the runtime just reported as ``outcome``."""
        name = node.binding.name
        run = SkillRun(name, skill_kind(name), outcome.node, outcome.status, outcome.message, outcome.start,
                       outcome.end, trajectory=self._trajectory_of(node))
        run.collisions = self._collisions_between(run.start, run.end)
        truth = self.true_goal(node)
        if truth is not None and getattr(node, "goal_pose", None) is not None:
            distance, angle = node.goal_pose.distance_to(truth)
            run.goal_error_mm, run.goal_error_deg = round(distance * 1000, 2), round(angle, 2)
        if truth is not None:
            distance, angle = self.robot.tcp_pose().distance_to(truth)
            run.tcp_error_mm, run.tcp_error_deg = round(distance * 1000, 2), round(angle, 2)
        self._settle_pick(final=False)
        if run.status != "SUCCESS":
            run.reason = f"{name} {run.status.lower()}: {run.message}"
        elif run.collisions:
            run.reason = f"collision during {name}: {run.collisions[0]}"
        elif run.kind == "pick":
            self._score_pick(run)
        elif run.kind == "place":
            self._score_place(run, truth)
        elif run.kind == "pour":
            self._pour_runs.append(run)
            run.success, run.reason = False, "scored when the particles have settled"
        else:
            run.success = True
        self.runs.append(run)
        return run

    def _score_pick(self, run: SkillRun) -> None:
        if not self._grasped():
            run.reason = "pick: the container is not between the fingers"
            return
        tcp = self.robot.tcp_pose()
        self._object_in_tcp = tcp.inverse() * scoring.object_pose(self.robot, self.container)
        run.success, run.reason = True, "grasped"
        self._pending_pick, self._pick_height, self._max_rise, self._lifted = run, tcp.position[2], 0.0, False

    def _settle_pick(self, final: bool) -> None:
        """Decide the pending PICK once the arm rose (or at the end of the episode)."""
        run = self._pending_pick
        if run is None or not (final or self._max_rise >= LIFT_RISE_M):
            return
        if self._max_rise >= LIFT_RISE_M:
            run.details["lift_checked"] = True
            if not self._lifted:
                run.success, run.reason = False, "pick: the container was not lifted between the fingers"
            else:
                run.reason = "lifted between the fingers"
        else:
            run.details["lift_checked"] = False
        self._pending_pick = None

    def _score_place(self, run: SkillRun, truth: Pose | None) -> None:
        if truth is None:
            run.reason = "place: no true goal to compare with"
            return
        tilt = scoring.tilt_deg(scoring.object_pose(self.robot, self.container))
        run.details["tilt_deg"] = round(tilt, 2)
        if self._grasped():
            if run.tcp_error_mm > PLACE_TOLERANCE[0] * 1000 or run.tcp_error_deg > PLACE_TOLERANCE[1]:
                run.reason = (f"place: the TCP is {run.tcp_error_mm / 10:.1f} cm / {run.tcp_error_deg:.1f} deg "
                              "from the true goal")
            elif tilt > PLACE_TOLERANCE[1]:
                run.reason = f"place: the container is tilted {tilt:.1f} deg"
            else:
                run.success, run.reason = True, "aligned holding the container"
            return
        if self._object_in_tcp is None:
            run.reason = "place: released, but no grasp was recorded to know the target"
            return
        run.success, run.reason = scoring.placed(self.robot, self.container, truth * self._object_in_tcp)
        run.reason = f"place: {run.reason}"

    def finish(self, settle_s: float = 1.5) -> None:
        """End of the episode: let particles settle ``settle_s`` [s], then score the pours and pending PICK."""
        if self._pour_runs and settle_s > 0:
            self.robot.advance(settle_s)
        self._settle_pick(final=True)
        if self._pour_runs:
            fraction = scoring.fraction_in_box(self.robot, self.box, self.container)
            for run in self._pour_runs:
                run.details["fraction_in_box"] = round(fraction, 3)
            last = self._pour_runs[-1]
            last.success = fraction >= scoring.POUR_SUCCESS_FRACTION
            last.reason = f"pour: {fraction:.0%} of the particles in the box"
            for run in self._pour_runs[:-1]:
                run.reason = "pour: superseded by a later pour"

    # -- results ---------------------------------------------------------------------------------------
    def skill_success(self) -> dict[str, bool]:
        """Per skill kind: did any run of it succeed (ground truth)."""
        return {kind: any(r.success for r in self.runs if r.kind == kind)
                for kind in sorted({r.kind for r in self.runs})}

    def first_failure(self) -> str:
        """Why the episode failed first (a failed skill's reason, or a collision), '' if nothing failed."""
        failed = next((r for r in self.runs if not r.success), None)
        return failed.reason if failed is not None else self.first_collision()

    def first_collision(self) -> str:
        """The episode's first arm collision, said as a reason ('' if there was none)."""
        if not self.collisions.collisions:
            return ""
        c = self.collisions.collisions[0]
        return f"collision: {c.link} hit {c.other} at {c.time - self.t0:.2f} s"


class PickPlacePour:
    """The ``pick_place_pour`` scorer (:mod:`skilldsl.launch.scoring`): a :class:`Judge` of the run, which
    succeeds when PICK, PLACE and POUR all succeeded, each after the ones before it, and the arm never collided
    (the study's task success). ``container`` and ``box`` name the scene's objects."""

    def __init__(self, robot, run, container: str = "container", box: str = "drop_box") -> None:
        self.judge = Judge(robot, run.task.params, run.task.task.marker_ids, container, box)

    def hear(self, outcome, node) -> None:
        if outcome.kind == "skill" and node is not None:
            self.judge.skill_ended(node, outcome)

    def score(self, result):
        from skilldsl.evaluation.metrics import chained
        from skilldsl.launch.scoring import Score

        judge = self.judge
        judge.finish()
        succeeded = judge.skill_success()
        ssr = chained({kind: succeeded.get(kind, False) for kind in SKILL_KINDS})
        collisions = len(judge.collisions.collisions)
        success = all(ssr.values()) and collisions == 0
        summary = "pick, place and pour succeeded" if success else (judge.first_failure() or "a skill did not run")
        return Score(success, summary, {
            "runs": [r.to_dict() for r in judge.runs], "skill_success": succeeded,
            "first_failure": judge.first_failure(), "collisions": collisions,
            "first_collision": judge.first_collision(), "perception": judge.perception.summary()})
