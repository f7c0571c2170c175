"""The wiping task's actions and conditions (the :mod:`skilldsl.wiping` plugin registers them).

* ``action wipe_plan(start = (x, y), end = (x, y), rows = 3, spacing = 8 cm)`` starts a pass over the rows
  of a :class:`~skilldsl.wiping.plan.WipePlan` (row 0 next) and writes skill 1's first goal
  (``bb.wipe_resume``), skill 2's goals (``bb.wipe_leave``) and the camera's look-out pose
  (``bb.wipe_lookout``) to the blackboard.
* ``action wipe_row(force = 10 N, tolerance = 2 cm, skill = "wipe")``: skill 3 (:mod:`skilldsl.wiping.wipe_row`).
* ``condition off_track()``: while a row is in progress, the pad is farther than the tolerance (in the table
  plane) from where the row's path has it, or it lost contact (normal force below a quarter of the setpoint).
* ``condition table_clear()``: perception (the wrist camera, now) sees no part outside the target zone (with
  a margin for perception's error). The parts it sees outside are remembered: the next ``wipe_plan`` (a
  further pass) lays its rows through them, starting behind the rearmost.
"""

from __future__ import annotations

import numpy as np
import py_trees

from skilldsl.nodes.base import Leaf
from skilldsl.wiping.perception import detect_parts
from skilldsl.wiping.plan import WipePlan
from skilldsl.wiping.state import get_state
from skilldsl.wiping.tool import tcp_to_pad
from skilldsl.wiping.wipe_row import WipeRow

Status = py_trees.common.Status
#: a part counts as in the zone for ``table_clear()`` only this far [m] past the zone line (perception
#: places parts to about 3 mm); scoring uses the line itself
PERCEPTION_MARGIN = 0.008


class WipePlanAction(Leaf):
    """Start a pass over the rows (see the module docstring); SUCCESS at once."""

    def __init__(self, plan: WipePlan, name: str = "wipe_plan", source: str | None = None):
        super().__init__(name, source)
        self.plan = plan

    def update(self) -> Status:
        state = get_state(self.context)
        plan = self.plan.covering(state.parts_left)   # a further pass: rows through the parts left
        state.start_pass(plan)
        self.context.write("wipe_resume", state.resume_pose())
        self.context.write("wipe_lookout", plan.lookout(hand_eye=self._hand_eye()))
        shift = np.linalg.norm(np.subtract(plan.start, self.plan.start))
        self.feedback_message = f"pass {state.passes}: {plan.rows} rows" + (
            f", starting {shift * 100:.1f} cm further back" if shift > 0 else "")
        return Status.SUCCESS

    def _hand_eye(self):
        """The wrist camera in the TCP frame, from one camera frame (None without a camera)."""
        frame = self.robot.camera_frame()
        return None if frame is None else self.robot.tcp_pose().inverse() * frame.camera_pose


def _vector2(value, what: str) -> tuple[float, float]:
    array = np.asarray(value, dtype=float).ravel()
    if array.size not in (2, 3) or not np.all(np.isfinite(array)):
        raise ValueError(f"{what} must be a point (x, y) on the table, got {value!r}")
    return float(array[0]), float(array[1])


def make_wipe_plan(start, end, rows: float = 3, spacing: float = 0.08) -> Leaf:
    """Factory of ``action wipe_plan``."""
    if float(rows) != int(rows) or int(rows) < 1:
        raise ValueError(f"rows must be a whole number >= 1, got {rows}")
    plan = WipePlan(_vector2(start, "start"), _vector2(end, "end"), int(rows), float(spacing))
    return WipePlanAction(plan)


def make_wipe_row(force: float = 10.0, tolerance: float = 0.02, skill: str = "wipe") -> Leaf:
    """Factory of ``action wipe_row`` (skill 3)."""
    return WipeRow("wipe", skill, force, tolerance)


def off_track(env) -> bool:
    """``condition off_track()``: see the module docstring."""
    state = get_state(env.context)
    if state.track is None or state.expected is None:
        return False
    pad = tcp_to_pad(env.robot.tcp_pose()).position
    if np.linalg.norm((pad - state.expected)[:2]) > state.tolerance:
        return True
    bias = state.bias if state.bias is not None else np.zeros(3)
    normal = float((np.asarray(env.robot.force(), dtype=float) - bias)[2])
    return normal < 0.25 * state.setpoint


def table_clear(env) -> bool:
    """``condition table_clear()``: no part seen outside the target zone (wrist camera, now)."""
    state = get_state(env.context)
    frame = env.robot.camera_frame()
    if frame is None or state.plan is None:
        return False
    parts = detect_parts(frame)
    inside = state.plan.along(parts) >= state.plan.zone_margin + PERCEPTION_MARGIN if len(parts) else np.zeros(0, bool)
    outside = int(np.count_nonzero(~inside))
    env.context.write("wipe_parts_left", outside)
    state.parts_seen = (len(parts), outside)
    state.parts_left = parts[~inside] if len(parts) else np.zeros((0, 3))
    return outside == 0
