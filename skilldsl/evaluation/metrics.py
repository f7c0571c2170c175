"""Reproduction and success metrics of the comparative study (eqs. 11-15).

Trajectory metrics compare a generated trajectory with a demonstration started from the same start and goal::

    rmse_position(demo, generated)          # [m]    eq. 11 on positions
    rmse_orientation_deg(demo, generated)   # [deg]  eq. 11 on geodesic angles
    hausdorff(demo, generated)              # [m]    eq. 12, time independent
    jerk(generated)                         # [m^2/s^5] eq. 13, integrated squared jerk

Trajectories of different lengths are aligned by phase: the generated trajectory is resampled (linear
position, SLERP orientation) at the demonstration's phases ``(t - t0) / (tN - t0)``, so both are compared
sample by sample over their whole motion whatever their durations and sampling periods. With
``align="time"`` the generated trajectory is instead resampled at the demonstration's times since its start
(held at its last sample if it is shorter), eq. 11 taken literally; this suits encoders whose output runs
on past the requested duration while it converges (DMP), where phase alignment would compare the
demonstration with a time-compressed copy of the reproduction.

``tsr`` and ``ssr`` (eqs. 14-15) are success rates of task and skill executions; ``ssr`` counts a skill
only when every skill before it succeeded in the same execution (:func:`chained`), as the study does.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

import numpy as np
from scipy.spatial.distance import directed_hausdorff
from scipy.spatial.transform import Rotation, Slerp

from skilldsl.demos import Trajectory
from skilldsl.geometry import angle_between_deg

__all__ = [
    "ALIGNMENTS",
    "align_by_phase",
    "align_by_time",
    "aligned",
    "chained",
    "hausdorff",
    "jerk",
    "rmse_orientation_deg",
    "rmse_position",
    "ssr",
    "tsr",
]


ALIGNMENTS = ("phase", "time")


def align_by_phase(reference: Trajectory, trajectory: Trajectory) -> Trajectory:
    """``trajectory`` resampled at the phases of ``reference``, on ``reference``'s time stamps.

    Position and gripper are interpolated linearly in phase, orientation by SLERP.
    """
    return _resample(trajectory, trajectory.phase(), reference.phase(), reference.t)


def align_by_time(reference: Trajectory, trajectory: Trajectory) -> Trajectory:
    """``trajectory`` resampled at ``reference``'s times since its first sample (each measured from its own
    start); held at its first/last sample outside its time span."""
    source = trajectory.t - trajectory.t[0]
    target = np.clip(reference.t - reference.t[0], source[0], source[-1])
    return _resample(trajectory, source, target, reference.t)


def aligned(reference: Trajectory, trajectory: Trajectory, align: str = "phase") -> Trajectory:
    """``trajectory`` sampled like ``reference`` by ``align`` = ``"phase"`` or ``"time"``."""
    if align == "phase":
        return align_by_phase(reference, trajectory)
    if align == "time":
        return align_by_time(reference, trajectory)
    raise ValueError(f"align must be one of {ALIGNMENTS}, got {align!r}")


def _resample(trajectory: Trajectory, source: np.ndarray, target: np.ndarray, t: np.ndarray) -> Trajectory:
    """``trajectory`` (parameterised by the increasing ``source``) at ``target``, stamped with times ``t``."""
    if len(trajectory) == 1 or source[-1] == source[0]:
        index = np.zeros(len(t), dtype=int)
        return Trajectory(t, trajectory.position[index], trajectory.quaternion[index], trajectory.gripper[index])
    position = np.column_stack([np.interp(target, source, trajectory.position[:, k]) for k in range(3)])
    gripper = np.interp(target, source, trajectory.gripper)
    quaternion = Slerp(source, Rotation.from_quat(trajectory.quaternion))(target).as_quat()
    return Trajectory(t, position, quaternion, gripper)


def rmse_position(demo: Trajectory, generated: Trajectory, align: str = "phase") -> float:
    """Root mean square position error [m] over the demonstration's samples (eq. 11), ``generated`` aligned
    to them by ``align`` (``"phase"`` or ``"time"``)."""
    squared = np.sum((demo.position - aligned(demo, generated, align).position) ** 2, axis=1)
    return float(np.sqrt(np.mean(squared)))


def rmse_orientation_deg(demo: Trajectory, generated: Trajectory, align: str = "phase") -> float:
    """Root mean square geodesic orientation error [deg] over the demonstration's samples (eq. 11).

    The per-sample error is the angle of the relative rotation between the two orientations (in [0, 180]),
    so it does not depend on quaternion signs or on a reference frame. ``align`` as :func:`rmse_position`.
    """
    angles = angle_between_deg(demo.quaternion, aligned(demo, generated, align).quaternion)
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


def chained(successes: Mapping[str, bool]) -> dict[str, bool]:
    """One execution's successes per skill, in execution order, as the study counts them: a skill succeeded
    only when it did *and* every skill before it did (a PLACE that reaches its goal after a failed PICK is
    no success; a skill that never ran, because an earlier one failed, is a failure).

    >>> chained({"pick": False, "place": True, "pour": True})
    {'pick': False, 'place': False, 'pour': False}
    """
    result, chain = {}, True
    for skill, success in successes.items():
        chain = chain and bool(success)
        result[skill] = chain
    return result


def ssr(outcomes: Mapping[str, Iterable[bool]]) -> dict[str, float]:
    """Skill success rate per skill (eq. 15): ``{skill: n_success / n_total}``.

    ``outcomes`` maps each skill, in execution order, to its outcome in each execution of the task (the
    same executions, in the same order, for every skill). As in the study, a skill counts as a success in
    an execution only if every skill before it succeeded there too (:func:`chained`), whatever its own
    outcome says.
    """
    columns = {skill: [bool(s) for s in results] for skill, results in outcomes.items()}
    if len({len(c) for c in columns.values()}) > 1:
        raise ValueError("ssr needs one outcome per execution for every skill: "
                         + ", ".join(f"{skill} {len(c)}" for skill, c in columns.items()))
    executions = [chained(dict(zip(columns, row, strict=True))) for row in zip(*columns.values(), strict=True)]
    return {skill: tsr(e[skill] for e in executions) for skill in columns}
