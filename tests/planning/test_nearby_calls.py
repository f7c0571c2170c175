"""The dry run plans each skill call also from the starts the cell's tracking may leave and to the goals its
perception may see: a model whose path jumps for a small error in either is a warning that says which.

The skill calls here are made-up movers whose path is a straight line with a bump: how high the bump is grows
with how far the start (or the goal) is from the one the call was planned with, so whether the cell would
refuse the path is known in advance (the workspace box ends at 0.70 m).
"""

from __future__ import annotations

import numpy as np
import pytest

from skilldsl.demos import Trajectory
from skilldsl.planning.dry_run import (
    PERCEPTION_ANGLE_DEG,
    PERCEPTION_POSITION,
    SETTLE_ANGLE_DEG,
    SETTLE_POSITION,
    PlanningRobot,
)

DURATION, DT = 4.0, 0.02


class BumpyCall:
    """A skill call whose path rises ``per_mm`` [m] for every mm its start is off the nominal one and
    ``per_deg`` [m] for every degree its goal's tool axis is tilted from the nominal one."""

    def __init__(self, start, goal, per_mm: float = 0.0, per_deg: float = 0.0):
        self.nominal_start, self.goal_pose = start, goal
        self.per_mm, self.per_deg = per_mm, per_deg

    def generate_from(self, start, goal=None) -> Trajectory:
        goal = self.goal_pose if goal is None else goal
        off_mm = 1000 * np.linalg.norm(start.position - self.nominal_start.position)
        z_nominal, z_goal = self.goal_pose.rotation.as_matrix()[:, 2], goal.rotation.as_matrix()[:, 2]
        tilt_deg = np.degrees(np.arccos(np.clip(z_nominal @ z_goal, -1.0, 1.0)))
        t = np.arange(0.0, DURATION + DT / 2, DT)
        s = 10 * (t / DURATION) ** 3 - 15 * (t / DURATION) ** 4 + 6 * (t / DURATION) ** 5
        position = start.position + s[:, None] * (goal.position - start.position)
        position[:, 2] += np.sin(np.pi * s) * (self.per_mm * off_mm + self.per_deg * tilt_deg)
        quaternion = np.tile(start.quaternion, (len(t), 1))
        return Trajectory(t, position, quaternion, np.ones(len(t)))


@pytest.fixture
def robot():
    from skilldsl.scenes.load import load_scene
    from skilldsl.sim.description import load_robot

    planner = PlanningRobot(load_scene("scenario1"), load_robot())
    yield planner
    planner.close()


def _plan(robot: PlanningRobot, call: BumpyCall) -> list:
    robot.mover = call
    robot.execute(call.generate_from(robot.tcp_pose()))
    return [finding for _, finding in robot.findings]


def _call(robot: PlanningRobot, **sensitivity) -> BumpyCall:
    start = robot.tcp_pose()
    return BumpyCall(start, start.translated([0.0, 0.1, -0.2], frame="world"), **sensitivity)


def _moved_mm(finding) -> int:
    return int(finding.note.split("which moves this path ")[1].split(" mm")[0])


def test_a_path_that_moves_little_for_small_errors_plans_clean(robot):
    # a 1 mm bump per mm of start and per degree of tilt: at most 1.5 mm higher, far inside the workspace
    assert _plan(robot, _call(robot, per_mm=0.001, per_deg=0.001)) == []
    assert robot.motions_checked == 1


def test_a_path_that_jumps_for_a_goal_as_far_off_as_perception_sees_it_is_a_warning(robot):
    # 0.3 m per degree: the goal tilted by perception's error lifts the path above the workspace
    (finding,) = _plan(robot, _call(robot, per_deg=0.3))
    assert finding.problem.startswith("the path leaves the workspace")
    assert finding.note.startswith(f"to a goal {PERCEPTION_POSITION * 1000:g} mm / {PERCEPTION_ANGLE_DEG:g} deg "
                                   "off, where perception may see it")
    assert 300 <= _moved_mm(finding) <= 301      # 0.3 m per degree, tilted 1 degree (and 0.6 mm along)


def test_a_path_that_jumps_for_a_start_as_far_off_as_tracking_leaves_it_is_a_warning(robot):
    (finding,) = _plan(robot, _call(robot, per_mm=0.2))       # 1.5 mm off: 0.3 m up
    assert finding.problem.startswith("the path leaves the workspace")
    assert finding.note.startswith(f"from a start {SETTLE_POSITION * 1000:g} mm / {SETTLE_ANGLE_DEG:g} deg off")
    assert 300 <= _moved_mm(finding) <= 302      # 0.3 m, and the start's 1.5 mm along
