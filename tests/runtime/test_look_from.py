"""look_from(pose): the TCP goes to the pose in a straight line, perception runs there, a held object stays
held; a pose the robot refuses fails the node with the reason."""

from __future__ import annotations

import skilldsl
from skilldsl.robot.kinematic import KinematicRobot

SCENE = {"markers": {1: {"position": [0.4, 0.0, 0.05], "rpy_deg": [0, 0, 0], "graspable": True}},
         "home": {"position": [0.4, 0.0, 0.06], "rpy_deg": [180, 0, 0]},
         "workspace": {"min": [0.0, -0.5, 0.0], "max": [0.8, 0.5, 0.6]}}


def _run(body: str, robot: KinematicRobot, folder):
    text = f"""task look
param down: vector = (180 deg, 0 deg, 0 deg)
marker drink = 1
tree {{
    sequence memory {{
{body}
    }}
}}
"""
    path = folder / "look.task"
    path.write_text(text)
    return skilldsl.run_task(path, robot=robot, max_time=30)


def test_look_from_reaches_the_pose_keeps_the_grasp_and_sees_from_there(tmp_path):
    robot = KinematicRobot(SCENE)
    result = _run("""        gripper close
        look_from(pose((0.3, 0.2, 0.4), down))
        condition near(tcp(), pose((0.3, 0.2, 0.4), down), 1 mm, 1 deg)
        condition holding() and marker_visible(drink)""", robot, tmp_path)
    assert result.status == "SUCCESS", result.reason
    looked = [o for o in result.outcomes if o.node.endswith("look_from")]
    assert looked[0].message == "seen from there: drink"
    assert robot.held_marker() == 1 and abs(robot.observe_markers()[1].pose.position[2] - 0.39) < 1e-6


def test_a_refused_observation_pose_fails_with_the_reason(tmp_path):
    robot = KinematicRobot(SCENE)
    result = _run("        look_from(pose((0.3, 0.2, 0.9), down))", robot, tmp_path)
    assert result.status == "FAILURE" and "look_from" in result.reason and "refused" in result.reason
    assert robot.tcp_pose().distance_to(robot.home_pose)[0] < 1e-9      # it never moved
