"""Skill 1 (wipe_reach, rdmp) rotated to a new direction and scaled x2 in height keeps its shape."""

import numpy as np
import pytest

from skilldsl.geometry import Pose
from skilldsl.skills.folder import Skill
from skilldsl.wiping.plan import WipePlan
from skilldsl.wiping.wipe_row import skill_roots


@pytest.fixture(scope="module")
def reach():
    return Skill.find("wipe_reach", skill_roots())


def _profile(traj, start, goal):
    """(along, height above the chord) of a trajectory's positions relative to its start->goal chord."""
    chord = goal - start
    n = chord / np.linalg.norm(chord)
    rel = traj.position - start
    along = rel @ n
    up = np.array([0.0, 0.0, 1.0]) - n[2] * n
    up /= np.linalg.norm(up)
    return along / np.linalg.norm(chord), rel @ up


def test_rotated_and_height_scaled_reach_keeps_its_shape(reach):
    plan = WipePlan((0.32, -0.08), (0.52, -0.08), rows=3)
    rotated = WipePlan((0.48, -0.12), (0.48, 0.10), rows=3)   # experiment 3: direction turned by 90 deg
    results = {}
    for name, p, scale in (("base", plan, 1.0), ("rotated", rotated, 1.0), ("rotated_x2", rotated, 2.0)):
        start, goal = p.leave(0), p.approach(1)
        traj = reach.generate(start, goal, encoder="rdmp", shape_scale=(1.0, scale))
        results[name] = (_profile(traj, start.position, goal.position), traj, goal)
    (along0, h0), _, _ = results["base"]
    for name, scale in (("rotated", 1.0), ("rotated_x2", 2.0)):
        (along, h), traj, goal = results[name]
        grid = np.linspace(0.05, 0.95, 19)
        base_h = np.interp(grid, along0, h0)
        new_h = np.interp(grid, along, h)
        # same profile, height x scale (eq. 13 scales the forcing term, not the goal attractor: within 5%)
        assert np.max(np.abs(new_h - scale * base_h)) < 0.05 * scale * np.max(base_h), name
        assert np.linalg.norm(traj.position[-1] - goal.position) < 0.003
    # the x2 reach clears the parts: its peak above the chord is twice the taught one (and > 5 cm)
    peak = np.max(results["rotated_x2"][0][1])
    assert peak == pytest.approx(2 * np.max(h0), rel=0.05) and peak > 0.05


def test_orientation_follows_the_rotated_goal(reach):
    rotated = WipePlan((0.48, -0.12), (0.48, 0.10), rows=3)
    start, goal = rotated.leave(0), rotated.approach(1)
    traj = reach.generate(start, goal, encoder="rdmp", shape_scale=(1.0, 2.0))
    end = Pose(traj.position[-1], traj.quaternion[-1])
    assert end.distance_to(goal)[1] < 1.0
