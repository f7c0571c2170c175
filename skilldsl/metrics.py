"""Reproduction and success metrics of the comparative study (eqs. 11-15).

Trajectory metrics compare a generated trajectory with a demonstration started from the same start and goal::

    rmse_position(demo, generated)          # [m]    eq. 11 on positions
    rmse_orientation_deg(demo, generated)   # [deg]  eq. 11 on geodesic angles
    hausdorff(demo, generated)              # [m]    eq. 12, time independent
    jerk(generated)                         # [m^2/s^5] eq. 13, integrated squared jerk

Trajectories of different lengths are aligned by phase: the generated trajectory is resampled (linear
position, SLERP orientation) at the demonstration's phases ``(t - t0) / (tN - t0)``, so both are compared
sample by sample over their whole motion whatever their durations and sampling periods.

``tsr`` and ``ssr`` (eqs. 14-15) are success rates of task and skill executions.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

import numpy as np
from scipy.spatial.distance import directed_hausdorff
from scipy.spatial.transform import Rotation, Slerp

from skilldsl.demos import Trajectory
from skilldsl.geometry import angle_between_deg

__all__ = [
    "align_by_phase",
    "hausdorff",
    "jerk",
    "rmse_orientation_deg",
    "rmse_position",
    "ssr",
    "tsr",
]


def align_by_phase(reference: Trajectory, trajectory: Trajectory) -> Trajectory:
    """``trajectory`` resampled at the phases of ``reference``, on ``reference``'s time stamps.

    Position and gripper are interpolated linearly in phase, orientation by SLERP.
    """
    source_phase = trajectory.phase()
    target_phase = reference.phase()
    if len(trajectory) == 1 or source_phase[-1] == 0:
        index = np.zeros(len(reference), dtype=int)
        return Trajectory(reference.t, trajectory.position[index], trajectory.quaternion[index],
                          trajectory.gripper[index])
    position = np.column_stack([np.interp(target_phase, source_phase, trajectory.position[:, k]) for k in range(3)])
    gripper = np.interp(target_phase, source_phase, trajectory.gripper)
    quaternion = Slerp(source_phase, Rotation.from_quat(trajectory.quaternion))(target_phase).as_quat()
    return Trajectory(reference.t, position, quaternion, gripper)


def rmse_position(demo: Trajectory, generated: Trajectory) -> float:
    """Root mean square position error [m] over the demonstration's samples (eq. 11)."""
    aligned = align_by_phase(demo, generated)
    squared = np.sum((demo.position - aligned.position) ** 2, axis=1)
    return float(np.sqrt(np.mean(squared)))


def rmse_orientation_deg(demo: Trajectory, generated: Trajectory) -> float:
    """Root mean square geodesic orientation error [deg] over the demonstration's samples (eq. 11).

    The per-sample error is the angle of the relative rotation between the two orientations (in [0, 180]),
    so it does not depend on quaternion signs or on a reference frame.
    """
    aligned = align_by_phase(demo, generated)
    angles = angle_between_deg(demo.quaternion, aligned.quaternion)
    return float(np.sqrt(np.mean(angles**2)))


def hausdorff(demo: Trajectory, generated: Trajectory) -> float:
    """Symmetric Hausdorff distance [m] between the two position paths (eq. 12).

    Time independent: it compares the sets of visited positions, so no phase alignment is needed.
    """
    forward = directed_hausdorff(demo.position, generated.position)[0]
    backward = directed_hausdorff(generated.position, demo.position)[0]
    return float(max(forward, backward))


def jerk(trajectory: Trajectory) -> float:
    """Integrated squared jerk of the position, J = integral of |d^3 p / dt^3|^2 dt, in m^2/s^5 (eq. 13).

    Eq. 13 of the study prints the second derivative and its tables label J in m/s^3; the quantity named
    "integrated squared jerk" is the integral of the squared third derivative, whose unit is m^2/s^5, and
    that is what this returns. The third derivative is estimated by third-order divided differences (exact
    for cubic polynomials, also on non-uniform time stamps); the integral is the duration times the mean
    squared jerk weighted by each window's length. Needs at least 4 samples (0.0 below that).
    """
    t, p = trajectory.t, trajectory.position
    if len(t) < 4:
        return 0.0
    d1 = np.diff(p, axis=0) / np.diff(t)[:, None]
    d2 = np.diff(d1, axis=0) / (t[2:] - t[:-2])[:, None]
    d3 = 6.0 * np.diff(d2, axis=0) / (t[3:] - t[:-3])[:, None]
    weights = t[3:] - t[:-3]
    mean_squared = np.sum(weights * np.sum(d3**2, axis=1)) / np.sum(weights)
    return float(mean_squared * (t[-1] - t[0]))


def tsr(successes: Iterable[bool]) -> float:
    """Task success rate n_success / n_total (eq. 14) of a sequence of episode outcomes."""
    outcomes = [bool(s) for s in successes]
    if not outcomes:
        raise ValueError("tsr needs at least one outcome")
    return sum(outcomes) / len(outcomes)


def ssr(outcomes: Mapping[str, Iterable[bool]]) -> dict[str, float]:
    """Skill success rate per skill (eq. 15): ``{skill: n_success / n_total}``.

    ``outcomes`` maps each skill name to its execution outcomes. As in the study, a skill that was never
    attempted because an earlier one failed should be recorded as a failure by the caller.
    """
    return {skill: tsr(results) for skill, results in outcomes.items()}
