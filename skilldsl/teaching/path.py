"""A teacher's recorded motion in stages: through keyframes, each stage ending at rest, then a dwell.

Every demonstration of a skill reaches the same stage at the same phase (each stage takes a fixed share of the
moving time), so phase-indexed encoders (GMR) average like with like: the final descent stays vertical instead
of mixing the descent of one demonstration with the transfer of another.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from skilldsl.demos import Trajectory
from skilldsl.geometry import Pose
from skilldsl.teaching.motion import via_point_motion


def between(first: Pose, second: Pose, at: float = 0.5, turn: float | None = None, bow: float = 0.0,
            lift: float = 0.0) -> Pose:
    """The pose ``at`` of the way from ``first`` to ``second``, turned ``turn`` (default ``at``) of the rotation
    (SLERP), pushed sideways by ``bow`` [m] (horizontally, perpendicular to first -> second) and up by ``lift``."""
    direction = second.position - first.position
    side = np.cross([0.0, 0.0, 1.0], direction)
    norm = np.linalg.norm(side)
    side = side / norm if norm > 1e-9 else np.array([0.0, 1.0, 0.0])
    position = (1.0 - at) * first.position + at * second.position + bow * side + [0.0, 0.0, lift]
    return Pose(position, slerp_quaternion(first, second, at if turn is None else turn))


def slerp_quaternion(first: Pose, second: Pose, fraction: float) -> np.ndarray:
    from scipy.spatial.transform import Rotation, Slerp

    return Slerp([0.0, 1.0], Rotation.from_quat([first.quaternion, second.quaternion]))([fraction]).as_quat()[0]


@dataclass(frozen=True)
class Pause:
    """Holding still for ``seconds`` between two stages, closing (True), opening (False) or keeping (None) the
    gripper meanwhile."""

    seconds: float
    closing: bool | None = None


def staged_motion(stages: list, shares: list[float], moving_s: float, dwell_s: float,
                  gripper: float, closing: bool | None, tremor_m: float = 0.0, tremor_deg: float = 0.0,
                  rng: np.random.Generator | None = None) -> Trajectory:
    """A motion through each stage's poses (a :func:`via_point_motion`, ending at rest) taking its ``shares``
    of ``moving_s`` seconds, the gripper at ``gripper``, with a :class:`Pause` wherever ``stages`` holds one;
    then ``dwell_s`` of holding still at the end, closing (``closing=True``), opening (False) or keeping (None)
    the gripper there. ``shares`` has one share per stage of poses."""
    motion, share = None, iter(shares)
    for stage in stages:
        if isinstance(stage, Pause):
            motion = with_dwell(motion, stage.seconds, stage.closing)
            continue
        opening = gripper if motion is None else float(motion.gripper[-1])
        part = via_point_motion(stage, moving_s * next(share), gripper=(opening, opening), tremor_m=tremor_m,
                                tremor_deg=tremor_deg, rng=rng)
        motion = part if motion is None else _append(motion, part)
    return with_dwell(motion, dwell_s, closing)


def _append(motion: Trajectory, part: Trajectory) -> Trajectory:
    """``part`` after ``motion`` (its first sample, where ``motion`` ends, left out)."""
    return Trajectory(np.concatenate([motion.t, part.t[1:] + motion.t[-1]]),
                      np.concatenate([motion.position, part.position[1:]]),
                      np.concatenate([motion.quaternion, part.quaternion[1:]]),
                      np.concatenate([motion.gripper, part.gripper[1:]]))


def with_dwell(motion: Trajectory, dwell_s: float, closing: bool | None) -> Trajectory:
    """Append ``dwell_s`` of holding still at the end, switching the gripper there (closing or opening) over
    the first 60% of it."""
    dt = motion.t[1] - motion.t[0]
    extra = np.arange(1, int(round(dwell_s / dt)) + 1)
    t = np.concatenate([motion.t, motion.t[-1] + extra * dt])
    position = np.vstack([motion.position, np.repeat(motion.position[-1:], len(extra), axis=0)])
    quaternion = np.vstack([motion.quaternion, np.repeat(motion.quaternion[-1:], len(extra), axis=0)])
    start_opening = motion.gripper[-1]
    end_opening = start_opening if closing is None else (0.0 if closing else 1.0)
    ramp = np.clip((t - motion.t[-1]) / max(dwell_s * 0.6, dt), 0.0, 1.0)
    gripper = np.where(t <= motion.t[-1], motion.gripper[np.minimum(np.arange(len(t)), len(motion) - 1)],
                       start_opening + (end_opening - start_opening) * ramp)
    return Trajectory(t, position, quaternion, gripper)
