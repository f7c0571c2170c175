"""The ``straight_line`` encoder: a straight move from start to goal with a minimum-jerk time law.

Nothing is learned but what the base class learns from the demonstrations: their mean duration and the
gripper profile. It shows the two methods an encoder implements.
"""

import numpy as np

from skilldsl.encoders import Encoder, Rollout


class StraightLine(Encoder):
    name = "straight_line"

    def __init__(self, dt: float = 0.02, smoothing_s: float = 0.0):
        super().__init__(dt=dt, smoothing_s=smoothing_s)

    def _fit(self, states, demos):
        pass  # the base class has learned the mean duration and the gripper profile

    def _generate(self, start, goal, duration, dt, **params):
        duration = duration or self.mean_duration_
        t = np.arange(0.0, duration + dt / 2, dt)
        phase = t / t[-1]
        s = 10 * phase**3 - 15 * phase**4 + 6 * phase**5
        return Rollout(t, start + s[:, None] * (goal - start), phase)
