"""A virtual teacher that demonstrates PICK, PLACE and POUR the way a person guiding the arm would.

Each demonstration differs like demonstrations by different people do: duration (about 8-16 s), path shape
(approach height, sideways bow), and tremor-level noise. The planned motion is then executed on a robot
and what the robot actually did (its TCP pose and gripper) is recorded at 50 Hz by :func:`record`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from skilldsl.demos import Trajectory
from skilldsl.geometry import Pose
from skilldsl.teaching.motion import via_point_motion
from skilldsl.teaching.path import between, with_dwell

RECORD_RATE_HZ = 50.0


@dataclass(frozen=True)
class TeacherStyle:
    """How one person demonstrates: drawn from a seed by :meth:`draw`."""

    duration_s: float
    approach_height_m: float
    bow_m: float
    tremor_m: float = 4e-4
    tremor_deg: float = 0.25
    dwell_s: float = 1.0

    @classmethod
    def draw(cls, rng: np.random.Generator, min_duration: float = 8.0, max_duration: float = 16.0) -> TeacherStyle:
        return cls(
            duration_s=float(rng.uniform(min_duration, max_duration)),
            approach_height_m=float(rng.uniform(0.07, 0.14)),
            bow_m=float(rng.normal(0.0, 0.03)),
        )


def plan_pick(start: Pose, grasp: Pose, style: TeacherStyle, rng: np.random.Generator) -> Trajectory:
    """Open gripper, move over the object, descend onto the grasp pose, close and hold still."""
    above = grasp.translated([0, 0, style.approach_height_m], frame="world")
    via = [start, between(start, above, bow=style.bow_m), above, grasp]
    return with_dwell(via_point_motion(via, style.duration_s - style.dwell_s, tremor_m=style.tremor_m,
                                        tremor_deg=style.tremor_deg, rng=rng), style.dwell_s, closing=True)


def plan_place(start: Pose, place: Pose, style: TeacherStyle, rng: np.random.Generator,
               release: bool = True) -> Trajectory:
    """Lift the held object, carry it over the target, lower it onto the place pose and let go (or, with
    ``release=False``, keep holding it there: PLACE_TO_ALIGN)."""
    lift = start.translated([0, 0, style.approach_height_m], frame="world")
    above = place.translated([0, 0, style.approach_height_m], frame="world")
    via = [start, lift, between(lift, above, bow=style.bow_m), above, place]
    motion = via_point_motion(via, style.duration_s - style.dwell_s, gripper=(0.0, 0.0),
                              tremor_m=style.tremor_m, tremor_deg=style.tremor_deg, rng=rng)
    return with_dwell(motion, style.dwell_s, closing=False if release else None)


def plan_pour(start: Pose, pour: Pose, style: TeacherStyle, rng: np.random.Generator) -> Trajectory:
    """Holding the container, rise slightly and tilt it over the receiving box into the pour pose."""
    rise = between(start, pour, turn=0.35, lift=0.3 * style.approach_height_m)
    via = [start, rise, pour]
    motion = via_point_motion(via, style.duration_s - style.dwell_s, gripper=(0.0, 0.0),
                              tremor_m=style.tremor_m, tremor_deg=style.tremor_deg, rng=rng)
    return with_dwell(motion, style.dwell_s, closing=None)


PLANNERS = {"pick": plan_pick, "place": plan_place, "pour": plan_pour}


def record(robot, plan: Trajectory, rate_hz: float = RECORD_RATE_HZ, gripper: str = "measured") -> Trajectory:
    """Execute ``plan`` on ``robot`` (a :class:`skilldsl.robot.Robot`) and record its TCP and gripper.

    The gripper is commanded from the plan's gripper profile; samples are taken every 1/``rate_hz`` seconds
    of robot time until the motion has ended. ``gripper`` chooses the recorded gripper channel:
    ``"measured"`` the finger opening (it stops at the object's width on a grasp), ``"command"`` the
    opening the teacher commanded (0 = close), which is what a skill must replay to grasp again.
    """
    if gripper not in ("measured", "command"):
        raise ValueError(f"gripper must be 'measured' or 'command', not {gripper!r}")
    from skilldsl.robot import MotionStatus

    period = 1.0 / rate_hz
    closes_at = _switch_time(plan)
    robot.execute(plan)
    samples, t0, gripper_sent = [], robot.time, False
    while True:
        now = robot.time - t0
        if closes_at is not None and not gripper_sent and now >= closes_at:
            robot.set_gripper(float(plan.gripper[-1]))
            gripper_sent = True
        pose = robot.tcp_pose()
        opening = robot.gripper_opening() if gripper == "measured" else float(np.interp(now, plan.t, plan.gripper))
        samples.append((now, pose.position, pose.quaternion, opening))
        if now >= plan.t[-1] and robot.motion().status is not MotionStatus.RUNNING:
            break
        robot.advance(period)
    t, position, quaternion, gripper = (np.array(column) for column in zip(*samples, strict=True))
    return Trajectory(t, position, quaternion, np.clip(gripper, 0.0, 1.0))


def _switch_time(plan: Trajectory) -> float | None:
    """When the plan's gripper starts its last change (its first sample 1e-3 away from the opening before the
    change), if the arm rests from then on (the dwell at the end); None otherwise. A switch while the arm moves
    (a pause between stages) is left to the trajectory's gripper channel: commanding the gripper on its own
    would end the arm's motion."""
    gripper = plan.gripper
    away = np.nonzero(np.abs(gripper - gripper[-1]) > 1e-3)[0]
    if not away.size:
        return None
    start = int(away[-1])
    while start > 0 and gripper[start - 1] != gripper[start]:     # back to where the last change began
        start -= 1
    switch = start + int(np.argmax(np.abs(gripper[start:] - gripper[start]) > 1e-3))
    resting = np.allclose(plan.position[switch:], plan.position[-1], rtol=0.0, atol=1e-12)
    return float(plan.t[switch]) if resting else None
