"""What the wiping leaves of one run share: the plan, the row in progress, where to resume, and logs.

One :class:`WipeState` lives in the run's ``RunContext.services["wiping"]``. The leaves write the goals of
the position skills to the blackboard (``bb.wipe_resume``: skill 1's goal, the pad just above the row where
wiping continues; ``bb.wipe_leave``: skill 2's goal after a row; ``bb.wipe_lookout``: where the camera sees
the whole area).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from skilldsl.geometry import Pose
from skilldsl.wiping.plan import APPROACH_HEIGHT, WipePlan
from skilldsl.wiping.track import Track

SERVICE = "wiping"


@dataclass
class ForceSample:
    """One control step of wiping in contact: robot time [s], measured normal force and setpoint [N]."""

    time: float
    force: float
    setpoint: float


@dataclass
class WipeState:
    """See the module docstring. ``resume`` is the index into the row's path where wiping continues."""

    plan: WipePlan | None = None
    row: int = 0
    passes: int = 0
    path: object = None              # the row's generated wiping trajectory (TCP poses), or None
    track: Track | None = None
    resume: int = 0
    tolerance: float = 0.02
    setpoint: float = 10.0
    bias: np.ndarray | None = None    # F/T tare from the last wipe (wiper weight) [N]
    forces: list[ForceSample] = field(default_factory=list)
    off_track_events: list[tuple[float, str]] = field(default_factory=list)
    rows_done: int = 0
    expected: np.ndarray | None = None      # where the path has the pad now (while a row is wiped) [m]
    parts_seen: tuple[int, int] = (0, 0)   # (seen, outside the zone) at the last look
    parts_left: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))   # positions seen outside [m]

    def start_pass(self, plan: WipePlan) -> None:
        self.plan, self.row, self.path, self.track, self.resume = plan, 0, None, None, 0
        self.expected = None
        self.passes += 1

    def resume_pose(self):
        """Skill 1's goal: just above the row's start, or above the point where wiping stopped."""
        if self.path is None or self.resume == 0:
            return self.plan.approach(self.row)
        pose = Pose(self.path.position[self.resume], self.path.quaternion[self.resume])
        return pose.translated([0.0, 0.0, APPROACH_HEIGHT], frame="world")

    def finish_row(self) -> None:
        self.rows_done += 1
        self.row += 1
        self.path, self.track, self.resume, self.expected = None, None, 0, None


def get_state(context) -> WipeState:
    """The run's :class:`WipeState` (created on first use)."""
    return context.services.setdefault(SERVICE, WipeState())
