"""The plugin's action and condition, imported when a task that uses them is compiled."""

import numpy as np
from py_trees.common import Status

from skilldsl.nodes import Leaf

#: how far the arm reaches from its base [m]
REACH = 0.8


class Beep(Leaf):
    """``action beep(times = N)``: done at once; its message (in the run's outcomes) says how often it beeped."""

    def __init__(self, times: float):
        super().__init__("beep")
        self.times = int(times)

    def update(self) -> Status:
        self.feedback_message = " ".join(["beep"] * self.times)
        return Status.SUCCESS


def within_reach(env, marker: str) -> bool:
    """``condition within_reach(m)``: the marker, as perception last saw it, is within :data:`REACH` of the
    base. A marker never seen makes the condition fail with "marker 'm' not visible"."""
    return float(np.linalg.norm(env.marker_pose(marker).position)) < REACH
