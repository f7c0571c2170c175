"""docs/robots.md's tutorial as a test: a user's own arm, from a URDF in their folder and a robot file beside it
with its own TCP and gripper values, is checked, built and picks up the study's cup with the PICK skill taught
on the xArm6."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pybullet_data
import pytest

ROOT = Path(__file__).resolve().parents[2]

#: the tutorial's robot file: pybullet_data's Panda copied into the user's folder, a TCP 11.5 cm along the
#: hand and fingers that open to 7 cm only
ROBOT_FILE = """\
name: myarm
urdf: franka_panda/panda.urdf
arm:
  joints: [panda_joint1, panda_joint2, panda_joint3, panda_joint4, panda_joint5, panda_joint6, panda_joint7]
  home_q: [0.0, -0.5493, 0.0, -2.0441, 0.0, 1.4948, -0.7854]
tcp:
  link: panda_hand
  offset: {position: [0, 0, 0.115]}
gripper:
  joints: [panda_finger_joint1, panda_finger_joint2]
  finger_links: [panda_leftfinger, panda_rightfinger]
  open: 0.035
  closed: 0.0
  max_gap_m: 0.07
  force: 15.0
ft_sensor: {joint: panda_hand_joint}
camera:
  mount: {position: [0.075, 0, -0.13], rpy_deg: [0, -10, 0]}
"""

PICK_TASK = """\
task pick_and_lift
param grasp_offset: vector = (0, 0.053, -0.0355)
marker drink = 1
skill pick {{
    path: "{skills}/pick"
    encoder: dmp
}}
tree {{
    sequence memory "pick and lift" {{
        skill pick(goal = pose(drink).offset(grasp_offset).rotate(z, 90 deg).rotate(x, 180 deg))
        home
    }}
}}
"""


@pytest.fixture
def user_folder(tmp_path: Path) -> Path:
    shutil.copytree(Path(pybullet_data.getDataPath()) / "franka_panda", tmp_path / "franka_panda")
    (tmp_path / "myarm.yaml").write_text(ROBOT_FILE)
    (tmp_path / "pick.task").write_text(PICK_TASK.format(skills=ROOT / "skills"))
    return tmp_path


def test_a_user_robot_file_is_checked_built_and_picks_the_cup(user_folder):
    from skilldsl import api
    from skilldsl.sim import PyBulletRobot, scoring
    from skilldsl.sim.description import check_robot_file

    description = check_robot_file(user_folder / "myarm.yaml")
    assert description.name == "myarm"
    assert description.urdf == str(user_folder / "franka_panda" / "panda.urdf")     # the user's copy
    assert (description.gripper_max_gap, description.tcp_offset.position[2]) == (0.07, 0.115)
    with PyBulletRobot("scenario1", seed=0, arm=str(user_folder / "myarm.yaml")) as robot:
        assert robot.gripper_opening() > 0.95
        _, _, grip = robot.arm.joint_state()
        assert grip == pytest.approx(0.035, abs=1e-3)          # open is the file's 3.5 cm per finger
        result = api.run_task(user_folder / "pick.task", robot=robot)
        assert result.status == "SUCCESS", result.reason
        assert robot.holding()
        # ground truth, for scoring only: the cup came up with the hand, between the fingers
        assert scoring.lifted_between_fingers(robot, "container")
        assert scoring.object_pose(robot, "container").position[2] > 0.2
        assert robot.tcp_pose().distance_to(robot.home_pose)[0] < 0.01
        assert np.isfinite(robot.wrench()).all()


def test_the_cli_runs_a_task_on_the_user_robot_file(user_folder):
    import subprocess
    import sys

    task = user_folder / "gripper.task"
    task.write_text("task gripper_only\ntree {\n    sequence memory {\n        gripper close\n        gripper open\n"
                    "        home\n    }\n}\n")
    done = subprocess.run([sys.executable, "-m", "skilldsl.cli", "run", str(task), "--robot", "pybullet",
                           "--arm", str(user_folder / "myarm.yaml")], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stdout + done.stderr
    assert "task gripper_only: SUCCESS" in done.stdout
