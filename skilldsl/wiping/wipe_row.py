"""Skill 3: one wiping row, the taught in-plane motion with force control along the table normal.

:class:`WipeRow` generates the row's motion with the ``wipe`` skill (rdmp, from the row's start to its end,
rotated to the row's direction) and streams it to the robot one control step at a time: the in-plane
position follows the taught path (plus the compliance offset a push causes), the normal position follows
:class:`~skilldsl.wiping.force.ContactForceController` on the wrist F/T sensor's normal force (tared out of
contact). It first lowers the pad until contact (the path waits), then wipes; someone pushing the tool before
the pad touches the table (beyond the compliance's deadband) makes it wait, taking neither a tare nor a
contact from the push. It FAILS when the tool leaves
its track (pad farther than the tolerance, in the table plane, from where the path has it now: pushed
sideways, ahead or back) or loses contact, keeping where it was so that the
next run continues from there (``bb.wipe_resume``, skill 1's goal); it SUCCEEDS at the end of the row.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import py_trees

from skilldsl.demos import Trajectory
from skilldsl.geometry import Pose
from skilldsl.nodes.base import Leaf
from skilldsl.robot.base import MotionRefused
from skilldsl.shipped import SKILLS
from skilldsl.wiping.force import ContactForceController, InPlaneCompliance, Tare
from skilldsl.wiping.state import ForceSample, get_state
from skilldsl.wiping.tool import tcp_to_pad
from skilldsl.wiping.track import ContactWatch, Track

Status = py_trees.common.Status
NORMAL = np.array([0.0, 0.0, 1.0])
#: control steps of tare readings before contact, and the longest wait for contact [s]
TARE_STEPS, CONTACT_TIMEOUT = 3, 2.0
#: how far back [s of the path] wiping resumes after leaving the track (re-sweeps what was pushed)
RESUME_BACK = 0.4


def skill_roots() -> list[Path]:
    """Where skill folders are looked up: ./skills, then the shipped skills (skilldsl.shipped)."""
    return [Path("skills"), SKILLS]


class WipeRow(Leaf):
    """Skill 3 (see the module docstring): ``force`` [N] setpoint, off-track ``tolerance`` [m]."""

    def __init__(self, name: str = "wipe_row", skill: str = "wipe", force: float = 10.0, tolerance: float = 0.02,
                 source: str | None = None):
        super().__init__(name, source)
        if not force > 0:
            raise ValueError(f"force must be positive, got {force}")
        if not tolerance > 0:
            raise ValueError(f"tolerance must be positive, got {tolerance}")
        self.skill_name, self.setpoint, self.tolerance = skill, float(force), float(tolerance)
        self._skill = None

    def setup(self, **kwargs) -> None:
        super().setup(**kwargs)
        from skilldsl.skills.folder import Skill

        self._skill = Skill.find(self.skill_name, skill_roots())
        self._skill.encoder()       # train or load before the first tick

    # -- lifecycle ------------------------------------------------------------------------------------------
    def initialise(self) -> None:
        self.feedback_message = ""
        self.state = get_state(self.context)
        state = self.state
        state.setpoint, state.tolerance = self.setpoint, self.tolerance
        if state.plan is None:
            self._error = "no wiping plan: run action wipe_plan first"
            return
        self._error = None
        if state.path is None:
            state.path = self._row_path(state)
            pads = np.array([tcp_to_pad(Pose(p, q)).position for p, q in zip(state.path.position,
                                                                             state.path.quaternion, strict=True)])
            state.track = Track(state.path.t - state.path.t[0], pads)
        self.index = float(state.resume)
        self.force = ContactForceController(self.setpoint)
        self.compliance = InPlaneCompliance()
        self.contact = ContactWatch(self.setpoint)
        self.tare = Tare()
        self.started = self.robot.time
        self._last_time: float | None = None
        tcp = self.robot.tcp_pose()
        plan_pad = state.track.points[int(self.index)]
        self.force.offset = -(tcp_to_pad(tcp).position[2] - plan_pad[2])   # start where the pad is now
        self.setpoint_pose = tcp

    def _row_path(self, state) -> Trajectory:
        start, end = state.plan.row_points(state.row)
        return self._skill.generate(state.plan.pad_pose(start), state.plan.pad_pose(end), encoder="rdmp")

    def update(self) -> Status:
        if self._error is not None:
            return self.fail(self._error)
        robot, state = self.robot, self.state
        now = robot.time
        dt = now - self._last_time if self._last_time is not None else getattr(robot, "control_period", 0.02)
        if dt <= 0:                 # ticked again without the robot's clock moving: nothing new to do
            return Status.RUNNING
        self._last_time = now
        wrench = np.asarray(robot.wrench(), dtype=float)
        pushed_before_contact = not self.contact.made and self.compliance.yields(wrench[:3], NORMAL)
        if self.tare.count < TARE_STEPS and not self.contact.made and not pushed_before_contact:
            self.tare.add(wrench[:3])
            state.bias = self.tare.bias
        force = wrench[:3] - (state.bias if state.bias is not None else 0.0)
        normal = float(force @ NORMAL)
        pad = tcp_to_pad(robot.tcp_pose()).position
        k, _ = state.track.nearest(pad)
        if self.contact.made:
            state.resume = max(0, min(int(self.index), k) - int(RESUME_BACK / dt))
        state.expected = state.track.points[int(self.index)]
        deviation = float(np.linalg.norm((pad - state.expected)[:2]))
        if deviation > self.tolerance:
            return self._leave(f"off track: the tool is {deviation * 100:.1f} cm from the wiping path "
                               f"(tolerance {self.tolerance * 100:.1f} cm)")
        if pushed_before_contact and now - self.started <= CONTACT_TIMEOUT:
            # while someone pushes the tool, neither a tare nor a contact reading means anything: the pad
            # yields and waits for the push to end
            self.compliance.update(force, NORMAL, dt)
            return self._stream(dt)
        if self.contact.update(normal, now):
            return self._leave(f"contact lost: {normal:.1f} N for {self.contact.timeout:.2f} s "
                               f"(setpoint {self.setpoint:.1f} N)")
        if not self.contact.made and now - self.started > CONTACT_TIMEOUT:
            return self._leave(f"no contact with the table within {CONTACT_TIMEOUT:.1f} s")
        if self.contact.made:
            state.forces.append(ForceSample(now, normal, self.setpoint))
            self.index = min(self.index + 1.0, len(state.track.points) - 1)
        if self.tare.count >= TARE_STEPS or self.contact.made:
            self.force.update(normal, dt)
        self.compliance.update(force, NORMAL, dt)
        if self.contact.made and self.index >= len(state.track.points) - 1:
            self.feedback_message = f"row {state.row + 1} wiped at {self.setpoint:.1f} N"
            robot.stop()
            self.context.write("wipe_leave", state.plan.leave(state.row))
            state.finish_row()
            return Status.SUCCESS
        return self._stream(dt)

    def _target(self) -> Pose:
        state = self.state
        k = int(self.index)
        planned = Pose(state.path.position[k], state.path.quaternion[k])
        shift = self.compliance.offset - self.force.offset * NORMAL
        return planned.translated(shift, frame="world")

    def _stream(self, dt: float) -> Status:
        target = self._target()
        previous = self.setpoint_pose
        gap = np.linalg.norm(target.position - previous.position)
        limit = 0.15 * dt      # never jump: at most 15 cm/s between control steps
        if gap > limit:
            target = Pose(previous.position + (target.position - previous.position) * limit / gap, target.quaternion)
        segment = Trajectory(np.array([0.0, dt]), np.vstack([previous.position, target.position]),
                             np.vstack([previous.quaternion, target.quaternion]), np.ones(2))
        try:
            self.robot.execute(segment)
        except MotionRefused as refused:
            return self._leave(f"motion refused: {refused}")
        self.setpoint_pose = target
        return Status.RUNNING

    def _leave(self, why: str) -> Status:
        self.state.off_track_events.append((self.robot.time, why))
        self.robot.stop()
        return self.fail(why)

    def terminate(self, new_status: Status) -> None:
        if new_status is Status.INVALID and self.status is Status.RUNNING and self.context is not None:
            self.robot.stop()       # halted mid-row (a FAILURE has stopped the arm already)
        if self.context is not None and getattr(self, "state", None) is not None:
            self.context.write("wipe_resume", self.state.resume_pose())
