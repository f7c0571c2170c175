"""The virtual teacher's PLACE_RELEASE (the study's PLACE): the container carried to the spot beside the box and
let go there; the demonstration passes the teacher's own check (the PLACE scoring rule) and is the committed one."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from threadpoolctl import threadpool_limits

from skilldsl.demos import load_demo
from skilldsl.geometry import Pose
from skilldsl.teaching.scenarios import RELEASE_BESIDE_BOX_M, demonstrate, release_pose, teaching_scene

DEMOS = Path(__file__).resolve().parents[1] / "skills" / "place_release" / "demos"


@pytest.mark.parametrize("box_y, side", [(0.15, -1.0), (-0.1, 1.0), (0.0, 1.0)])
def test_the_release_spot_lies_beside_the_box_towards_the_table_centre(box_y, side):
    box = Pose([0.4, box_y, 0.0], [0.0, 0.0, 0.0, 1.0])
    spot = release_pose(box)
    np.testing.assert_allclose(spot.position[:2], [0.4, box_y + side * RELEASE_BESIDE_BOX_M])
    # pointing down; the container's bottom (5.5 cm below the TCP at the grasp) 5 mm above the table
    np.testing.assert_allclose(spot.rotation.apply([0, 0, 1.0]), [0, 0, -1.0], atol=1e-12)
    assert spot.position[2] == pytest.approx(0.060)


#: how far [m] the committed demonstration may lie from one made here: 3 x the largest distance seen under the
#: stand-ins for another machine (0.47 mm; this machine 0.1 mm from the one committed on another CPU):
#: ``python tests/golden/perturbations.py --demo place_release``
COMMITTED_TOLERANCE = 0.0015


def test_a_place_release_demonstration_releases_the_container_at_the_spot_and_is_the_committed_one():
    with threadpool_limits(1):
        demo = demonstrate("place_release", seed=0, index=0)
        again = demonstrate("place_release", seed=0, index=0)
    # a pure function of its arguments on one machine: the same bits twice
    np.testing.assert_array_equal(again.trajectory.position, demo.trajectory.position)
    assert demo.outcome == "ok" and demo.attempts == 1          # the teacher's check (scoring.placed) passed
    trajectory = demo.trajectory
    # starts closed on the grasped container, ends open: the release
    assert trajectory.gripper[0] == 0.0 and trajectory.gripper[-1] == 1.0
    # the goal is the release spot of the scene's box (from the scene's data, not from the simulator)
    scene = teaching_scene("place_release", 0, 0)
    box = next(o for o in scene.objects if o.name == "drop_box").pose()
    np.testing.assert_allclose(demo.goal.position, release_pose(box).position, atol=1e-3)
    distance, angle = Pose(trajectory.position[-1], trajectory.quaternion[-1]).distance_to(demo.goal)
    assert distance < 0.01 and angle < 3.0
    # the committed demonstration is this one (skilldsl demos generate place_release)
    committed = load_demo(DEMOS / "demo_01.csv")
    np.testing.assert_allclose(committed.position, trajectory.position, atol=COMMITTED_TOLERANCE)
    np.testing.assert_allclose(committed.gripper, trajectory.gripper, atol=1e-6)   # commanded, not measured
