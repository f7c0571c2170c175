"""Teaching scenarios: the virtual teacher demonstrates PICK, PLACE and POUR in the simulated cell.

Each demonstration happens in a cell of its own, built from a random POUR_DRINK scene
(:func:`skilldsl.sim.scene.random_scene` with seeds of their own, so no demonstration shares a scene with
an evaluation): a container with particles and the receiving box somewhere on the table. Like a person
guiding the arm, the teacher knows where the objects really are (the teacher is not control code, so the
true object poses are allowed here) and brings the arm to the skill's start without recording; then the
skill itself is planned (:mod:`skilldsl.teaching.teacher`) and recorded at 50 Hz from the robot's own
joint encoders, with the gripper channel the teacher commanded. PICK and PLACE are demonstrated in
stages that end at rest (:func:`segmented_motion`), each taking a fixed share of the demonstration's
duration, so that all demonstrations of a skill are at the same stage at the same phase. A
demonstration that did not do its job (judged from ground truth: nothing grasped, container tilted,
particles spilled) is thrown away and demonstrated again in a new scene, as a person would.

The skills' start and goal poses, which the task files express relative to the ArUco tags:

* PICK: from around the home pose (the observation pose) to :data:`GRASP_IN_CONTAINER`, the TCP on the
  container's axis 5.5 cm above its bottom, pointing down, fingers closing across the container's y axis
  (away from the tag tab on its -x side); the gripper closes at the end.
* PLACE (PLACE_TO_ALIGN in POUR_DRINK): holding the container from the grasp, lift, carry and lower it to
  :func:`align_pose`: the TCP :data:`ALIGN_ABOVE_BOX` from the box's bottom centre along the base axes
  (the TCP 22 cm above the table, the container upright with its bottom 10 cm above the rim, 5 cm off the
  centre towards +y), pointing down with its x axis along the base x axis, without letting go.
* PLACE_RELEASE (the study's PLACE, Table V): holding the container from the grasp, lift, carry and lower it
  to :func:`release_pose` on the table beside the box and let go: the TCP :data:`RELEASE_BESIDE_BOX_M` from
  the box's bottom centre along the base y axis, on the side of the box towards the table's centre line,
  at the height that puts the container's bottom :data:`RELEASE_DROP_M` above the table, pointing down.
* POUR: from the aligned pose, tilt the container about the base x axis by about :data:`POUR_TILT_DEG`
  (rim towards -y, over the box centre: the xArm's comfortable pouring direction, whatever the box's yaw),
  and hold it there.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from skilldsl.demos import Trajectory
from skilldsl.geometry import Pose
from skilldsl.teaching.motion import via_point_motion
from skilldsl.teaching.teacher import TeacherStyle, bowed_midpoint, plan_pour, record, with_dwell

#: TCP pointing down (z along -z of the base), x along the base x axis.
DOWN = np.array([1.0, 0.0, 0.0, 0.0])
#: TCP at the grasp, in the container frame (bottom centre, z up) [m].
GRASP_IN_CONTAINER = Pose([0.0, 0.0, 0.055], DOWN)
#: TCP holding the container aligned for pouring: offset [m] from the box's bottom centre, base axes.
ALIGN_ABOVE_BOX = np.array([0.0, 0.05, 0.22])
#: Tilt [deg] of the pour about the base x axis; the teacher varies it by +-POUR_TILT_SPREAD.
POUR_TILT_DEG = 115.0
POUR_TILT_SPREAD_DEG = 6.0
#: Seeds of teaching scenes (far from those of the evaluation campaigns).
TEACHING_SEED_OFFSET = 900_000
#: How far [m] and how much [deg] about the vertical a PICK starts from the home pose.
START_RANGE_M = (0.05, 0.05, 0.04)
START_YAW_DEG = 20.0
#: Share of a PICK or PLACE demonstration spent still at the goal (closing the gripper): a fixed share, so
#: every demonstration arrives at the same phase.
DWELL_FRACTION = 0.15
#: Where PLACE_RELEASE puts the container: beside the box [m] along the base y axis, and its bottom this high
#: [m] above the table when the gripper opens (it drops the rest)
RELEASE_BESIDE_BOX_M = 0.20
RELEASE_DROP_M = 0.005
SKILLS = ("pick", "place", "pour", "place_release")
#: demonstrations per skill in the comparative study (PLACE_RELEASE is its PLACE: 5)
STUDY_COUNTS = {"pick": 9, "place": 5, "pour": 6, "place_release": 5}


def align_pose(box: Pose) -> Pose:
    """TCP holding the container aligned for pouring into the box standing at ``box`` (base frame)."""
    return Pose(box.position + ALIGN_ABOVE_BOX, DOWN)


def release_pose(box: Pose) -> Pose:
    """TCP releasing the container on the table beside the box standing at ``box`` (base frame): on the box's
    side towards y = 0, so that the spot stays on the reachable table wherever the box is."""
    side = -1.0 if box.position[1] > 0 else 1.0
    height = GRASP_IN_CONTAINER.position[2] + RELEASE_DROP_M
    return Pose(box.position + [0.0, side * RELEASE_BESIDE_BOX_M, height], DOWN)


def pour_pose(box: Pose, tilt_deg: float = POUR_TILT_DEG) -> Pose:
    """TCP at the end of the pour: the aligned pose tilted ``tilt_deg`` about the base x axis."""
    return align_pose(box).rotated([1.0, 0.0, 0.0], np.radians(tilt_deg), frame="world")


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


def _move(robot, goal: Pose, duration: float, gripper: float, via: tuple[Pose, ...] = ()) -> None:
    """A scripted, unrecorded motion of the teacher (bringing the arm to a skill's start)."""
    from skilldsl.robot import MotionStatus

    motion = via_point_motion([robot.tcp_pose(), *via, goal], duration, gripper=(gripper, gripper))
    robot.execute(motion)
    while robot.motion().status is MotionStatus.RUNNING:
        robot.advance(robot.control_period)
    if robot.motion().status is not MotionStatus.SUCCEEDED:
        raise DemonstrationFailed(f"setup motion failed: {robot.motion().message}")


def _close(robot) -> None:
    from skilldsl.robot import MotionStatus

    robot.set_gripper(0.0)
    while robot.motion().status is MotionStatus.RUNNING:
        robot.advance(robot.control_period)


def _truth(robot, name: str) -> Pose:
    from skilldsl.sim import scoring

    return scoring.object_pose(robot, name)


def _grasp_container(robot) -> None:
    """Teacher's setup: bring the open gripper around the container and close it."""
    grasp = _truth(robot, "container") * GRASP_IN_CONTAINER
    above = grasp.translated([0.0, 0.0, 0.12], frame="world")
    _move(robot, above, 3.0, 1.0)
    _move(robot, grasp, 2.0, 1.0)
    _close(robot)


def _pick_start(robot, rng: np.random.Generator) -> Pose:
    offset = rng.uniform(-1.0, 1.0, 3) * START_RANGE_M
    yaw = np.radians(rng.uniform(-START_YAW_DEG, START_YAW_DEG))
    start = robot.home_pose.translated(offset, frame="world").rotated([0.0, 0.0, 1.0], yaw, frame="world")
    _move(robot, start, 2.0, 1.0)
    return robot.tcp_pose()


def segmented_motion(segments: list[list[Pose]], fractions: list[float], style: TeacherStyle,
                     rng: np.random.Generator, gripper: float, closing: bool | None) -> Trajectory:
    """A teacher's motion in stages that each end at rest (go above the object, pause, go down), each
    stage taking its ``fractions`` share of the motion time, then the dwell that switches the gripper.

    Every demonstration of a skill then reaches the same stage at the same phase, so phase-indexed
    encoders (GMR) average like with like: the final descent stays vertical instead of mixing the
    descent of one demonstration with the transfer of another.
    """
    moving = style.duration_s - style.dwell_s
    parts, t0 = [], 0.0
    for via, fraction in zip(segments, fractions, strict=True):
        part = via_point_motion(via, moving * fraction, gripper=(gripper, gripper), tremor_m=style.tremor_m,
                                tremor_deg=style.tremor_deg, rng=rng)
        keep = slice(1, None) if parts else slice(None)
        parts.append(Trajectory(part.t[keep] + t0, part.position[keep], part.quaternion[keep], part.gripper[keep]))
        t0 = parts[-1].t[-1]
    motion = Trajectory(*(np.concatenate([getattr(p, k) for p in parts]) for k in ("t", "position", "quaternion",
                                                                                    "gripper")))
    return with_dwell(motion, style, closing=closing)


def _demonstrate_pick(robot, style: TeacherStyle, rng: np.random.Generator) -> tuple[Trajectory, Pose, str]:
    from skilldsl.sim import scoring

    start = _pick_start(robot, rng)
    goal = _truth(robot, "container") * GRASP_IN_CONTAINER
    above = goal.translated([0.0, 0.0, style.approach_height_m], frame="world")
    style = dataclasses.replace(style, dwell_s=DWELL_FRACTION * style.duration_s)
    plan = segmented_motion([[start, bowed_midpoint(start, above, style.bow_m), above], [above, goal]],
                            [0.7, 0.3], style, rng, gripper=1.0, closing=True)
    demo = record(robot, plan, gripper="command")
    _move(robot, robot.tcp_pose().translated([0.0, 0.0, 0.05], frame="world"), 1.5, 0.0)  # does it hold?
    if not scoring.lifted_between_fingers(robot, "container"):
        return demo, goal, "the container was not lifted between the fingers"
    return demo, goal, ""


def _carry(robot, goal: Pose, style: TeacherStyle, rng: np.random.Generator, release: bool) -> Trajectory:
    """Holding the container: lift it, carry it over ``goal``, lower it there and (``release``) let go."""
    style = dataclasses.replace(style, dwell_s=DWELL_FRACTION * style.duration_s)
    start = robot.tcp_pose()
    lift = start.translated([0.0, 0.0, style.approach_height_m], frame="world")
    above = goal.translated([0.0, 0.0, style.approach_height_m], frame="world")
    plan = segmented_motion([[start, lift], [lift, bowed_midpoint(lift, above, style.bow_m), above],
                             [above, goal]], [0.2, 0.55, 0.25], style, rng, gripper=0.0,
                            closing=False if release else None)
    return record(robot, plan, gripper="command")


def _demonstrate_place(robot, style: TeacherStyle, rng: np.random.Generator) -> tuple[Trajectory, Pose, str]:
    from skilldsl.sim import scoring

    _grasp_container(robot)
    goal = align_pose(_truth(robot, "drop_box"))
    demo = _carry(robot, goal, style, rng, release=False)
    tilt = scoring.tilt_deg(_truth(robot, "container"))
    distance, _ = robot.tcp_pose().distance_to(goal)
    if not scoring.lifted_between_fingers(robot, "container"):
        return demo, goal, "the container slipped out of the gripper"
    if tilt > 10.0 or distance > 0.015:
        return demo, goal, f"not aligned: {distance * 100:.1f} cm from the goal, tilted {tilt:.1f} deg"
    return demo, goal, ""


def _demonstrate_place_release(robot, style: TeacherStyle, rng: np.random.Generator) -> tuple[Trajectory, Pose, str]:
    """PLACE_RELEASE, judged by the PLACE rule: the container stands, released, within 1.5 cm / 10 deg of
    where the grasp puts it when the TCP is at the goal."""
    from skilldsl.sim import scoring

    _grasp_container(robot)
    in_hand = robot.tcp_pose().inverse() * _truth(robot, "container")
    goal = release_pose(_truth(robot, "drop_box"))
    demo = _carry(robot, goal, style, rng, release=True)
    robot.advance(0.5)   # let the released container settle before judging
    placed, why = scoring.placed(robot, "container", goal * in_hand)
    return demo, goal, "" if placed else why


def _demonstrate_pour(robot, style: TeacherStyle, rng: np.random.Generator) -> tuple[Trajectory, Pose, str]:
    from skilldsl.sim import scoring

    _grasp_container(robot)
    box = _truth(robot, "drop_box")
    align = align_pose(box)
    lift = robot.tcp_pose().translated([0.0, 0.0, 0.15], frame="world")
    _move(robot, align, 5.0, 0.0, via=(lift, align.translated([0.0, 0.0, 0.08], frame="world")))
    tilt = POUR_TILT_DEG + rng.uniform(-POUR_TILT_SPREAD_DEG, POUR_TILT_SPREAD_DEG)
    goal = pour_pose(box, tilt)
    demo = record(robot, plan_pour(robot.tcp_pose(), goal, style, rng), gripper="command")
    robot.advance(1.5)   # let the particles settle before judging
    fraction = scoring.fraction_in_box(robot, "drop_box", "container")
    if fraction < scoring.POUR_SUCCESS_FRACTION:
        return demo, goal, f"only {fraction:.0%} of the particles in the box"
    return demo, goal, ""


DEMONSTRATORS: dict[str, Callable] = {"pick": _demonstrate_pick, "place": _demonstrate_place,
                                      "pour": _demonstrate_pour, "place_release": _demonstrate_place_release}


def teaching_scene(skill: str, seed: int, index: int, attempt: int = 0, particles: int | None = None):
    """The random POUR_DRINK scene of demonstration ``index`` (attempt ``attempt``) of ``skill``."""
    from skilldsl.sim.scene import DEFAULT_PARTICLES, random_scene

    scene_seed = TEACHING_SEED_OFFSET + 10_000 * SKILLS.index(skill) + 100 * seed + 10 * index + attempt
    return random_scene(scene_seed, particles=DEFAULT_PARTICLES if particles is None else particles)


def demonstrate(skill: str, seed: int = 0, index: int = 0, max_attempts: int = 5,
                particles: int | None = None, arm=None) -> Demonstration:
    """Demonstration ``index`` of ``skill`` (pick, place, pour or place_release) by the teacher of ``seed``.

    ``arm``: the simulated arm (a shipped name, robot file or description; default the xArm6). A pure
    function of its arguments. Raises :class:`DemonstrationFailed` when ``max_attempts`` scenes in a
    row did not give a successful demonstration, and ValueError for an unknown skill.
    """
    from skilldsl.robot import MotionRefused
    from skilldsl.sim import PyBulletRobot

    if skill not in DEMONSTRATORS:
        raise ValueError(f"no teaching scenario for skill {skill!r} (known: {', '.join(SKILLS)})")
    reasons = []
    for attempt in range(max_attempts):
        rng = np.random.default_rng([seed, SKILLS.index(skill), index, attempt])
        style = TeacherStyle.draw(rng)
        spec = teaching_scene(skill, seed, index, attempt, particles)
        with PyBulletRobot(spec, seed=seed * 1000 + index, arm=arm) as robot:
            try:
                demo, goal, failure = DEMONSTRATORS[skill](robot, style, rng)
            except (DemonstrationFailed, MotionRefused) as error:
                reasons.append(str(error))
                continue
        if not failure:
            return Demonstration(skill, demo, spec.name, demo.start, goal, attempt + 1, "ok")
        reasons.append(failure)
    raise DemonstrationFailed(f"{skill}: no successful demonstration in {max_attempts} attempts: "
                              + "; ".join(reasons))
