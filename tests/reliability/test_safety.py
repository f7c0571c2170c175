"""Safety checks the motion the controller executes between samples, not only the samples."""

from __future__ import annotations

import numpy as np
import pytest

from skilldsl.demos import Trajectory
from skilldsl.robot import MotionRefused
from skilldsl.robot.safety import SafetyLimits, check_workspace

DOWN = [1.0, 0.0, 0.0, 0.0]


def _two_samples(a, b, duration=1.0) -> Trajectory:
    return Trajectory(np.array([0.0, duration]), np.array([a, b], dtype=float), np.array([DOWN, DOWN]),
                      np.ones(2))


def test_a_segment_between_allowed_samples_that_cuts_the_base_column_is_refused():
    a, b = (0.14, -0.2, 0.3), (0.14, 0.2, 0.3)  # both 0.24 m from the axis; the midpoint 0.14 m (< 0.15)
    limits = SafetyLimits()
    assert min(np.hypot(*a[:2]), np.hypot(*b[:2])) > limits.min_radius
    with pytest.raises(MotionRefused, match=r"leaves the workspace at t=0.50 s \(TCP at \[0.140, 0.000, 0.300\]"):
        check_workspace(_two_samples(a, b), limits)


def test_a_segment_that_stays_clear_of_the_column_passes():
    check_workspace(_two_samples((0.30, -0.2, 0.3), (0.30, 0.2, 0.3)), SafetyLimits())  # closest 0.30 m
    check_workspace(_two_samples((0.30, 0.0, 0.3), (0.30, 0.0, 0.3)), SafetyLimits())   # no motion at all
