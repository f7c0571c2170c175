"""Contact as a percept: the wrist force that neither the held load nor the motion explains.

The wrist F/T sensor (``Robot.wrench``) is compensated for the tool's own weight, so in free space it reads the
weight of what the fingers hold (a 0.22 kg cup of particles: Fz = -2.2 N) and little else. What it reads
beyond that load is contact: the gripper or the held object touching something. During one motion (a skill,
``home``, ``look_from``, a gripper command) the percept is

    contact(t) = |F(t) - F_load|

with F_load the mean of the motion's first :data:`STEADY_READINGS` consecutive *free* readings that agree
within :data:`STEADY_FORCE`: a tool hanging still in the air with whatever it holds (nothing pushes it sideways
or up by :data:`FREE_FORCE`). Until then the percept is zero (not armed): a motion that begins with its object
still standing on the table (PLACE right after the grasp: the closed chain of arm, weld and table reads 10-20 N
until lift-off, then swings through every value to the cup's weight within 0.6 s) is expected to touch until
it hangs free. While the motion's gripper channel moves, the fingers grasp or release, so the load
changes by design: the percept is not armed from then on (the fingers closing on the container are PICK's job,
not a collision).

What the percept does not remove, measured on the dev split's episodes: the inertia of the tool and the held
cup while the arm accelerates (<= 0.7 N for the demonstrated motions), particles sliding in the cup and leaving
it during a pour (<= 0.9 N). A skill's ``contact`` limit (skill.yaml; by default
:data:`skilldsl.skills.settings.DEFAULT_CONTACT_FORCE`) is set above them (docs/language.md, "Contact").

The percept keeps its peak since the motion began, so that a condition read after the motion was stopped
still knows that it touched (``guard(not contact(3 N)) { skill place(...) }`` then ``condition contact(3 N)``:
put down until it stands); a motion that arrives clears it (the next motion's guard starts from nothing). It
reads the sensor only when asked, at most once per robot time step: a task that never asks draws no sensor
noise (and its runs stay as they were).
"""

from __future__ import annotations

import numpy as np

from skilldsl.demos import Trajectory
from skilldsl.robot.base import Robot

#: a reading whose horizontal part and upward part are both below this [N] is the tool hanging free
FREE_FORCE = 1.0
#: the load is taken from this many consecutive free readings ...
STEADY_READINGS = 5
#: ... that lie within this [N] of their mean (the sensor's noise is 0.05 N; a lift-off sweeps through it)
STEADY_FORCE = 0.3
#: the gripper channel moving by more than this (of its [0, 1] range) is a grasp or a release
GRIPPER_MOVE = 0.05


class ContactMonitor:
    """The contact percept of one robot over a run's motions (see the module docstring)."""

    def __init__(self, robot: Robot) -> None:
        self.robot = robot
        self.start()

    def start(self, trajectory: Trajectory | None = None, gripper_moves: bool = False) -> None:
        """A motion begins now: ``trajectory`` the one it follows (None: the arm holds still), or a gripper
        command (``gripper_moves``: the fingers grasp or release; no contact is read)."""
        self._began = self.robot.time
        self._trajectory = trajectory
        self._gripper_times = None if trajectory is None else trajectory.t - trajectory.t[0]
        self._gripper_moves = gripper_moves
        self._load: np.ndarray | None = None
        self._settling: list[np.ndarray] = []
        self._time: float | None = None
        self._value = 0.0
        self.peak = 0.0
        self.peak_time: float | None = None

    def arrived(self) -> None:
        """The motion arrived where it was sent: what it felt is no longer news (the peak starts again from 0;
        the load stays what it was)."""
        self.peak, self.peak_time = 0.0, None

    def read(self) -> float:
        """The contact force [N] now (reading the sensor if it was not read at this robot time); updates
        :attr:`peak`."""
        now = self.robot.time
        if self._time is not None and now == self._time:
            return self._value
        self._time = now
        self._value = 0.0
        if self._gripper_moves or self._fingers_moving(now - self._began):
            self._gripper_moves = True    # a grasp or release has begun: the load is no longer known
            return 0.0
        force = np.asarray(self.robot.force(), dtype=float)
        if self._load is None:
            self._load = self._steady_load(force)
            if self._load is None:
                return 0.0
        self._value = float(np.linalg.norm(force - self._load))
        if self._value > self.peak:
            self.peak, self.peak_time = self._value, now - self._began
        return self._value

    def _steady_load(self, force: np.ndarray) -> np.ndarray | None:
        """The load once the last readings show the tool hanging still and free, else None."""
        self._settling = [*self._settling, force][-STEADY_READINGS:] if _free(force) else []
        if len(self._settling) < STEADY_READINGS:
            return None
        readings = np.array(self._settling)
        mean = readings.mean(axis=0)
        return mean if np.linalg.norm(readings - mean, axis=1).max() <= STEADY_FORCE else None

    def _fingers_moving(self, elapsed: float) -> bool:
        trajectory, t = self._trajectory, self._gripper_times
        if trajectory is None:
            return False
        commanded = float(np.interp(min(elapsed, t[-1]), t, trajectory.gripper))
        return abs(commanded - float(trajectory.gripper[0])) > GRIPPER_MOVE


def _free(force: np.ndarray) -> bool:
    """A tool hanging in the air with its load: nothing pushes it sideways or up."""
    return float(np.hypot(force[0], force[1])) < FREE_FORCE and float(force[2]) < FREE_FORCE
