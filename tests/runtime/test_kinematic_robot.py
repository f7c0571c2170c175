"""The kinematic robot: the Robot contract, perfect tracking, grasping, scenes."""

import numpy as np
import pytest
from robot_contract import check_robot_contract, straight_trajectory

from skilldsl.errors import UserError
from skilldsl.geometry import Pose
from skilldsl.robot import MotionRefused, MotionStatus
from skilldsl.robot.kinematic import KinematicRobot

SCENE = {
    "home": {"position": [0.3, 0.0, 0.4], "rpy_deg": [180, 0, 0]},
    "markers": {
        3: {"position": [0.4, 0.1, 0.05], "rpy_deg": [0, 0, 90], "graspable": True, "width": 0.3},
        7: {"position": [0.5, -0.2, 0.0], "quaternion": [0, 0, 0, 1], "visible": False},
    },
}


def test_kinematic_robot_satisfies_the_robot_contract():
    check_robot_contract(KinematicRobot(SCENE), position_tol=1e-9, angle_tol_deg=1e-6)


def test_tracking_is_perfect_at_every_sample():
    robot = KinematicRobot()
    start = robot.tcp_pose()
    goal = start.translated([0.1, 0, 0], frame="world")
    traj = straight_trajectory(start, goal, 1.0, 0.02, 1.0)
    robot.execute(traj)
    for k in range(1, 50):
        robot.advance(0.02)
        assert np.allclose(robot.tcp_pose().position, traj.position[k], atol=1e-9)


def test_grasp_carries_the_object_and_release_leaves_it():
    robot = KinematicRobot(SCENE)
    above = Pose([0.4, 0.1, 0.06], robot.home_pose.quaternion)
    robot.execute(straight_trajectory(robot.tcp_pose(), above, 1.0, 0.02, 1.0))
    robot.advance(1.1)
    robot.set_gripper(0.0)
    robot.advance(1.0)
    assert robot.holding() and robot.held_marker() == 3
    assert robot.gripper_opening() == pytest.approx(0.3)  # fingers stop on the object
    assert robot.motion().status is MotionStatus.SUCCEEDED
    lifted = above.translated([0, 0, 0.2], frame="world")
    robot.execute(straight_trajectory(above, lifted, 1.0, 0.02, 0.0))
    robot.advance(1.1)
    seen = robot.observe_markers()[3].pose
    assert seen.position == pytest.approx([0.4, 0.1, 0.25])  # moved rigidly with the TCP
    robot.set_gripper(1.0)
    robot.advance(0.6)
    assert not robot.holding()
    robot.execute(straight_trajectory(lifted, above, 1.0, 0.02, 1.0))
    robot.advance(1.1)
    assert robot.observe_markers()[3].pose.position == pytest.approx([0.4, 0.1, 0.25])


def test_closing_far_from_objects_or_already_closed_grasps_nothing():
    robot = KinematicRobot(SCENE)
    robot.set_gripper(0.0)
    robot.advance(1.0)
    assert not robot.holding() and robot.gripper_opening() == 0.0
    near = Pose([0.4, 0.1, 0.05], robot.home_pose.quaternion)
    robot.execute(straight_trajectory(robot.tcp_pose(), near, 1.0, 0.02, 0.0))
    robot.advance(1.1)
    assert not robot.holding()


def test_hidden_markers_are_not_observed_and_can_be_revealed():
    robot = KinematicRobot(SCENE)
    assert set(robot.observe_markers()) == {3}
    robot.set_marker_visible(7, True)
    assert set(robot.observe_markers()) == {3, 7}


def test_workspace_refusal_moves_nothing():
    scene = dict(SCENE, workspace={"min": [-1, -1, 0], "max": [1, 1, 1]})
    robot = KinematicRobot(scene)
    start = robot.tcp_pose()
    with pytest.raises(MotionRefused, match="workspace"):
        robot.execute(straight_trajectory(start, start.translated([0, 0, -0.5], "world"), 1.0, 0.02, 1.0))
    robot.advance(1.0)
    assert robot.tcp_pose() == start


def test_scene_file_and_errors(tmp_path):
    path = tmp_path / "scene.yaml"
    path.write_text("markers:\n  1: {position: [0.1, 0.2, 0.3], rpy_deg: [0, 0, 180]}\nwrench: [0, 0, 5, 0, 0, 0]\n")
    robot = KinematicRobot(path)
    assert robot.observe_markers()[1].pose.position == pytest.approx([0.1, 0.2, 0.3])
    assert robot.wrench()[2] == 5.0
    (tmp_path / "bad.yaml").write_text("markers:\n  one: {position: [0, 0, 0]}\n")
    with pytest.raises(UserError, match="marker ids are integers"):
        KinematicRobot(tmp_path / "bad.yaml")
    (tmp_path / "typo.yaml").write_text("marker: {}\n")
    with pytest.raises(UserError, match="unknown scene key"):
        KinematicRobot(tmp_path / "typo.yaml")
    with pytest.raises(UserError, match="not found"):
        KinematicRobot(tmp_path / "missing.yaml")


def test_a_grasp_point_away_from_the_tag_is_where_the_object_is_taken():
    # a tag on a tab 5 cm from the container's axis (along the tag's y axis, rotated 90 deg about z)
    scene = {"markers": {1: {"position": [0.4, 0.0, 0.05], "rpy_deg": [0, 0, 90], "graspable": True,
                             "grasp_point": [0, 0.05, 0]}}}
    robot = KinematicRobot(scene)
    at_tag = Pose([0.4, 0.0, 0.05], robot.home_pose.quaternion)
    robot.execute(straight_trajectory(robot.tcp_pose(), at_tag, 1.0, 0.02, 1.0))
    robot.advance(1.1)
    robot.set_gripper(0.0)
    robot.advance(1.0)
    assert not robot.holding()  # the tag is 5 cm from the grasp point: nothing between the fingers
    robot.set_gripper(1.0)
    robot.advance(1.0)
    on_axis = Pose([0.35, 0.0, 0.05], robot.home_pose.quaternion)  # tag y axis = world -x
    robot.execute(straight_trajectory(at_tag, on_axis, 1.0, 0.02, 1.0))
    robot.advance(1.1)
    robot.set_gripper(0.0)
    robot.advance(1.0)
    assert robot.holding() and robot.held_marker() == 1
