"""Checks of a skill's demonstrations before training (``skilldsl demos check``).

Each check looks for what makes a demonstration set teach something other than what its author meant, and
says where: the file and the line of the sample. What the CSV reader refuses (time running backwards, a
quaternion far from unit norm, a gripper outside its scale) is an error already when the file is read; these
are the problems a readable file can still have:

* ``gap``: a step between samples far longer than the usual one (a recorder that stalled);
* ``jump``: the TCP moving faster than an arm can (:data:`MAX_SPEED_M_S`, :data:`MAX_TURN_DEG_S`) between two
  samples (a frame mix-up, a lost tracker);
* ``sign flip``: a quaternion that changes sign between samples (q and -q are the same orientation, but a
  tool that interpolates components sees a half-turn; the preprocessing fixes it);
* ``millimetres``: positions beyond any workspace in metres (:data:`MAX_REACH_M`);
* ``gripper``: a gripper channel that never changes (fine for a skill that does not grasp);
* ``ends``: demonstrations that disagree in how they end: the gripper open in some and closed in others, or
  one moving or turning much farther than the rest (an outlier in the displacement from start to goal).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from skilldsl.demos.trajectory import Trajectory
from skilldsl.geometry import angle_between_deg

#: a step between samples this many times the median step is a gap
GAP_FACTOR = 3.0
#: TCP speeds [m/s, deg/s] no arm of the cell reaches between two samples
MAX_SPEED_M_S = 2.0
MAX_TURN_DEG_S = 360.0
#: positions farther than this from the base [m] are not metres in any cell
MAX_REACH_M = 3.0
#: a gripper channel that varies less than this never changes
GRIPPER_STILL = 1e-3
#: an end this many median absolute deviations (and at least ENDS_MIN_M / ENDS_MIN_DEG) from the others is an outlier
ENDS_MAD = 5.0
ENDS_MIN_M = 0.05
ENDS_MIN_DEG = 30.0


@dataclass(frozen=True)
class Finding:
    """One problem: ``severity`` error or warning, the ``check`` that found it, the file and line."""

    severity: str
    check: str
    message: str
    path: str
    line: int | None = None

    def __str__(self) -> str:
        where = f"{self.path}:{self.line}" if self.line else self.path
        return f"{where}: {self.severity}: {self.message} [{self.check}]"

    def to_dict(self) -> dict:
        return {"severity": self.severity, "check": self.check, "message": self.message, "path": self.path,
                "line": self.line}


@dataclass(frozen=True)
class Demo:
    """A demonstration to check: its trajectory, file and the file line of each sample."""

    trajectory: Trajectory
    path: str
    lines: list[int]

    def line(self, index: int) -> int | None:
        return self.lines[index] if 0 <= index < len(self.lines) else None


def check_demos(demos: list[Demo]) -> list[Finding]:
    """Every finding of every demonstration, then those of the set, in file order."""
    findings = []
    for demo in demos:
        for check in (_gaps, _jumps, _sign_flips, _millimetres, _gripper_still):
            findings += check(demo)
    return findings + _ends(demos)


def _gaps(demo: Demo) -> list[Finding]:
    steps = np.diff(demo.trajectory.t)
    usual = float(np.median(steps))
    found = np.nonzero(steps > GAP_FACTOR * usual)[0]
    return [Finding("warning", "gap", f"{steps[i]:.3g} s without a sample (the usual step is {usual:.3g} s)",
                    demo.path, demo.line(i + 1)) for i in found[:5]] + _more(found, 5, demo, "gap")


def _jumps(demo: Demo) -> list[Finding]:
    t = demo.trajectory
    steps = np.diff(t.t)
    speed = np.linalg.norm(np.diff(t.position, axis=0), axis=1) / steps
    turn = angle_between_deg(t.quaternion[:-1], t.quaternion[1:]) / steps
    found = np.nonzero((speed > MAX_SPEED_M_S) | (turn > MAX_TURN_DEG_S))[0]
    out = [Finding("error", "jump", f"the TCP jumps {np.linalg.norm(t.position[i + 1] - t.position[i]) * 100:.1f} cm "
                   f"/ {angle_between_deg(t.quaternion[i], t.quaternion[i + 1]):.0f} deg in {steps[i]:.3g} s "
                   f"(faster than {MAX_SPEED_M_S:g} m/s or {MAX_TURN_DEG_S:g} deg/s)", demo.path, demo.line(i + 1))
           for i in found[:5]]
    return out + _more(found, 5, demo, "jump")


def _sign_flips(demo: Demo) -> list[Finding]:
    q = demo.trajectory.quaternion
    found = np.nonzero(np.sum(q[:-1] * q[1:], axis=1) < 0)[0]
    if not found.size:
        return []
    return [Finding("warning", "sign flip", f"the quaternion changes sign here{_times(found)} (q and -q are the "
                    "same orientation; training fixes it, other tools may see a half-turn)",
                    demo.path, demo.line(found[0] + 1))]


def _millimetres(demo: Demo) -> list[Finding]:
    reach = np.linalg.norm(demo.trajectory.position, axis=1)
    if reach.max() <= MAX_REACH_M:
        return []
    i = int(np.argmax(reach))
    return [Finding("error", "millimetres", f"the TCP is {reach[i]:.4g} from the base: the format is metres, "
                    "these look like millimetres (divide by 1000)", demo.path, demo.line(i))]


def _gripper_still(demo: Demo) -> list[Finding]:
    g = demo.trajectory.gripper
    if np.ptp(g) > GRIPPER_STILL:
        return []
    return [Finding("warning", "gripper", f"the gripper stays at {g[0]:g} throughout (fine for a skill that does "
                    "not grasp or release; else the gripper column is missing its signal)", demo.path)]


def _ends(demos: list[Demo]) -> list[Finding]:
    if len(demos) < 2:
        return []
    findings = []
    closed = [bool(d.trajectory.gripper[-1] < 0.5) for d in demos]
    if 0 < sum(closed) < len(closed):
        odd = closed.count(True) < closed.count(False)
        names = ", ".join(Path(d.path).name for d, c in zip(demos, closed, strict=True) if c == odd)
        findings.append(Finding("error", "ends", f"the gripper ends {'closed' if odd else 'open'} in {names} and "
                                f"{'open' if odd else 'closed'} in the others", demos[0].path))
    moves = np.array([d.trajectory.position[-1] - d.trajectory.position[0] for d in demos])
    turns = np.array([angle_between_deg(d.trajectory.quaternion[0], d.trajectory.quaternion[-1]) for d in demos])
    for values, unit, least, scale in ((np.linalg.norm(moves - np.median(moves, axis=0), axis=1), "cm", ENDS_MIN_M,
                                        100.0), (np.abs(turns - np.median(turns)), "deg", ENDS_MIN_DEG, 1.0)):
        spread = max(float(np.median(values)), 1e-9)
        for demo, value in zip(demos, values, strict=True):
            if value > max(ENDS_MAD * spread, least):
                what = "moves" if unit == "cm" else "turns"
                findings.append(Finding("warning", "ends", f"this demonstration {what} {value * scale:.1f} {unit} "
                                        f"differently from start to end than the others do (typically "
                                        f"{spread * scale:.1f} {unit})", demo.path, demo.line(len(demo.lines) - 1)))
    return findings


def _times(found: np.ndarray) -> str:
    return f" and at {found.size - 1} more samples" if found.size > 1 else ""


def _more(found: np.ndarray, shown: int, demo: Demo, check: str) -> list[Finding]:
    if found.size <= shown:
        return []
    return [Finding("warning", check, f"{found.size - shown} more like these", demo.path)]
