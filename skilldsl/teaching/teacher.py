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
    via = [start, bowed_midpoint(start, above, style.bow_m), above, grasp]
    return with_dwell(via_point_motion(via, style.duration_s - style.dwell_s, tremor_m=style.tremor_m,
                                        tremor_deg=style.tremor_deg, rng=rng), style, closing=True)


def plan_place(start: Pose, place: Pose, style: TeacherStyle, rng: np.random.Generator,
               release: bool = True) -> Trajectory:
    """Lift the held object, carry it over the target, lower it onto the place pose and let go (or, with
    ``release=False``, keep holding it there: PLACE_TO_ALIGN)."""
    lift = start.translated([0, 0, style.approach_height_m], frame="world")
    above = place.translated([0, 0, style.approach_height_m], frame="world")
    via = [start, lift, bowed_midpoint(lift, above, style.bow_m), above, place]
    motion = via_point_motion(via, style.duration_s - style.dwell_s, gripper=(0.0, 0.0),
                              tremor_m=style.tremor_m, tremor_deg=style.tremor_deg, rng=rng)
    return with_dwell(motion, style, closing=False if release else None)


def plan_pour(start: Pose, pour: Pose, style: TeacherStyle, rng: np.random.Generator) -> Trajectory:
    """Holding the container, rise slightly and tilt it over the receiving box into the pour pose."""
    rise = Pose((start.position + pour.position) / 2 + [0, 0, 0.3 * style.approach_height_m],
                _slerp(start, pour, 0.35))
    via = [start, rise, pour]
    motion = via_point_motion(via, style.duration_s - style.dwell_s, gripper=(0.0, 0.0),
                              tremor_m=style.tremor_m, tremor_deg=style.tremor_deg, rng=rng)
    return with_dwell(motion, style, closing=None)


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


def with_dwell(motion: Trajectory, style: TeacherStyle, closing: bool | None) -> Trajectory:
    """Append ``dwell_s`` of holding still at the end, switching the gripper there (closing or opening)."""
    dt = motion.t[1] - motion.t[0]
    extra = np.arange(1, int(round(style.dwell_s / dt)) + 1)
    t = np.concatenate([motion.t, motion.t[-1] + extra * dt])
    position = np.vstack([motion.position, np.repeat(motion.position[-1:], len(extra), axis=0)])
    quaternion = np.vstack([motion.quaternion, np.repeat(motion.quaternion[-1:], len(extra), axis=0)])
    start_opening = motion.gripper[-1]
    end_opening = start_opening if closing is None else (0.0 if closing else 1.0)
    ramp = np.clip((t - motion.t[-1]) / max(style.dwell_s * 0.6, dt), 0.0, 1.0)
    gripper = np.where(t <= motion.t[-1], motion.gripper[np.minimum(np.arange(len(t)), len(motion) - 1)],
                       start_opening + (end_opening - start_opening) * ramp)
    return Trajectory(t, position, quaternion, gripper)


def bowed_midpoint(a: Pose, b: Pose, bow_m: float) -> Pose:
    """The midpoint of a->b pushed sideways (horizontally, perpendicular to a->b) by ``bow_m``."""
    direction = b.position - a.position
    side = np.cross([0.0, 0.0, 1.0], direction)
    norm = np.linalg.norm(side)
    side = side / norm if norm > 1e-9 else np.array([0.0, 1.0, 0.0])
    return Pose((a.position + b.position) / 2 + bow_m * side, _slerp(a, b, 0.5))


def _slerp(a: Pose, b: Pose, fraction: float) -> np.ndarray:
    from scipy.spatial.transform import Rotation, Slerp

    return Slerp([0.0, 1.0], Rotation.from_quat([a.quaternion, b.quaternion]))([fraction]).as_quat()[0]


def _switch_time(plan: Trajectory) -> float | None:
    """Time at which the plan's gripper starts to change, or None if it never does."""
    changed = np.nonzero(np.abs(plan.gripper - plan.gripper[0]) > 1e-3)[0]
    return float(plan.t[changed[0]]) if changed.size else None
