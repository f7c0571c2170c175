"""Robot files (docs/robots.md): the shipped xArm6 holds what the cell was wired with, a user robot file in
a temporary folder builds a working arm, and a robot file that cannot work is refused at its line."""

import shutil
import subprocess
import sys
from pathlib import Path

import jsonschema
import numpy as np
import pybullet_data
import pytest

import skilldsl
from skilldsl.errors import UserError
from skilldsl.files.datafile import schema
from skilldsl.geometry import Pose
from skilldsl.sim.description import ROBOTS_DIR, check_robot_file, load_robot, shipped_arms
from skilldsl.sim.robot import PyBulletRobot, RobotConfig

XARM6_FILE = ROBOTS_DIR / "xarm6.yaml"
ROOT_TASK = Path(__file__).resolve().parents[2] / "tasks" / "pour_drink.task"
TINY_TASK = """\
task tiny
tree {
    sequence memory {
        gripper close
        gripper open
        home(duration = 2 s)
    }
}
"""


def test_the_xarm6_file_holds_what_the_cell_was_wired_with():
    xarm = load_robot("xarm6")
    assert xarm.urdf == "xarm/xarm6_with_gripper.urdf"
    assert xarm.arm_joints == tuple(f"joint{i}" for i in range(1, 7))
    assert xarm.tcp_link == "xarm_gripper_base_link" and xarm.ft_joint == "gripper_fix"
    assert xarm.tcp_offset == Pose([0.0, 0.0, 0.16])
    assert (xarm.gripper_open, xarm.gripper_closed, xarm.gripper_max_gap) == (0.0, 0.85, 0.083)
    assert xarm.camera_mount == Pose([0.075, 0.0, -0.13]).rotated([0.0, 1.0, 0.0], np.radians(-10.0))
    assert np.array_equal(xarm.home_q, [0.0, -0.0803, -1.9901, 0.0, 2.0704, -1.5708])
    assert (xarm.camera_width, xarm.camera_height, xarm.camera_fov_deg) == (400, 300, 42.0)
    assert RobotConfig.for_arm(xarm) == RobotConfig()
    jsonschema.Draft202012Validator.check_schema(schema("robot"))
    assert load_robot() is xarm and load_robot(str(XARM6_FILE)) is xarm


@pytest.mark.parametrize("name", shipped_arms())
def test_the_shipped_robot_files_pass_every_check(name):
    checked = check_robot_file(ROBOTS_DIR / f"{name}.yaml")
    assert checked.name == name and checked.source == load_robot(name).source


def _user_arm(folder: Path, text: str | None = None, urdf: str = "xarm/xarm6_with_gripper.urdf") -> Path:
    path = folder / "myarm.yaml"
    text = text if text is not None else XARM6_FILE.read_text()
    path.write_text(text.replace("name: xarm6", "name: myarm").replace("xarm/xarm6_with_gripper.urdf", urdf))
    return path


def test_a_user_robot_file_with_its_urdf_beside_it_runs_a_task(tmp_path):
    shutil.copytree(Path(pybullet_data.getDataPath()) / "xarm", tmp_path / "xarm_copy")
    text = XARM6_FILE.read_text().replace("offset: {position: [0, 0, 0.16]}", "offset: {position: [0, 0, 0.17]}")
    arm = _user_arm(tmp_path, text, urdf="xarm_copy/xarm6_with_gripper.urdf")
    description = load_robot(arm)
    assert description.name == "myarm" and description.urdf == str(tmp_path / "xarm_copy" / "xarm6_with_gripper.urdf")
    task = tmp_path / "tiny.task"
    task.write_text(TINY_TASK)
    with PyBulletRobot(arm=arm) as robot, PyBulletRobot() as xarm:
        # the same joints, a TCP 1 cm further out along the flange's z axis
        moved = robot.tcp_pose().position - xarm.tcp_pose().position
        flange_z = xarm.tcp_pose().rotation.apply([0.0, 0.0, 1.0])
        assert np.allclose(moved, 0.01 * flange_z, atol=2e-4)
        result = skilldsl.run_task(str(task), robot=robot, max_time=20)
    assert result.status == "SUCCESS", result.reason


def _error_of(path: Path) -> UserError:
    with pytest.raises(UserError) as caught:
        load_robot(path)
    return caught.value


def _line_of(text: str, fragment: str) -> int:
    return next(i for i, line in enumerate(text.splitlines(), 1) if fragment in line)


BROKEN = [
    # (replace this, with this, the line that holds it, what the message says)
    ("link: xarm_gripper_base_link", "link: no_such_link", "has no link 'no_such_link'"),
    ("link: xarm_gripper_base_link", "link: link3", "outside the arm's chain: joint(s) joint4, joint5, joint6"),
    ("joint: gripper_fix", "joint: joint2", "joint 'joint2' moves"),
    ("joints: [joint1, joint2,", "joints: [joint1, joint9,", "no joint 'joint9'"),
    ("home_q: [0.0, -0.0803, -1.9901, 0.0, 2.0704, -1.5708]", "home_q: [0.0, -0.0803, -1.9901, 0.0, 2.0704]",
     "5 values for 6 arm joints"),
    ("home_q: [0.0, -0.0803, -1.9901, 0.0, 2.0704, -1.5708]", "home_q: [0.0, -0.0803, -1.9901, 0.0, 9.0, -1.5708]",
     "outside the joint limits at joint5"),
    ("mount: {position: [0.075, 0, -0.13], rpy_deg: [0, -10, 0]}",
     "mount: {position: [0.075, 0, -0.13], rpy_deg: [0, 180, 0]}", "does not look down onto the table"),
    ("closed: 0.85", "closed: 0.0", "closed must differ from open"),
    ("closed: 0.85", "closed: 1.2", "outside the limits of drive_joint"),
    ("  effort_margin: 2.0", "  effort_margin: 2.0\n  rest_q: [0, 0]", "2 values for 6 arm joints"),
    ("postures: {wiping: [0.0, -0.55, -0.55, 0.0, 1.1, 0.0]", "postures: {wiping: [0.0, -0.55, -0.55, 0.0, 9.0, 0.0]",
     "outside the joint limits at joint5"),
    ("fov_deg: 42", "fov_deg: 420", "420 is greater than or equal to the maximum of 180"),
    ("finger_friction: 1.2", "finger_frictoin: 1.2", "unknown robot key"),
]


@pytest.mark.parametrize("old, new, message", BROKEN, ids=[b[2] for b in BROKEN])
def test_a_robot_file_that_cannot_work_is_refused_at_its_line(tmp_path, old, new, message):
    text = XARM6_FILE.read_text()
    assert old in text
    path = _user_arm(tmp_path, text.replace(old, new))
    error = _error_of(path)
    assert message in error.message
    assert (error.path, error.line) == (str(path), _line_of(text.replace(old, new), new.splitlines()[-1]))


def test_a_missing_urdf_is_refused_before_anything_moves(tmp_path):
    path = _user_arm(tmp_path, urdf="nowhere/arm.urdf")
    error = _error_of(path)
    assert "cannot load 'nowhere/arm.urdf'" in error.message and error.line == _line_of(path.read_text(), "urdf:")


def test_the_cli_takes_an_arm_and_refuses_a_broken_one(tmp_path):
    task = tmp_path / "tiny.task"
    task.write_text(TINY_TASK)
    broken = _user_arm(tmp_path, XARM6_FILE.read_text().replace("link: xarm_gripper_base_link", "link: nope"))
    run = subprocess.run([sys.executable, "-m", "skilldsl.cli", "run", str(task), "--arm", str(broken)],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 2 and "Traceback" not in run.stderr
    assert f"{broken}:{_line_of(broken.read_text(), 'link: nope')}:" in run.stderr
    kinematic = subprocess.run([sys.executable, "-m", "skilldsl.cli", "run", str(task), "--robot", "kinematic",
                                "--arm", "xarm6"], capture_output=True, text=True, timeout=120)
    assert kinematic.returncode == 2 and "the kinematic robot has none" in kinematic.stderr


def test_eval_and_demos_check_the_arm_before_any_episode(tmp_path):
    from skilldsl.cli.eval import _arm, _with_arm
    from skilldsl.evaluation.campaign import EpisodeSpec

    broken = _user_arm(tmp_path, XARM6_FILE.read_text().replace("joint: gripper_fix", "joint: nope"))
    line = _line_of(broken.read_text(), "joint: nope")
    for command in (["eval", str(ROOT_TASK), "--campaign", "task", "--scenes", "1", "--out", str(tmp_path / "o")],
                    ["demos", "generate", "pick", "--count", "1", "--out", str(tmp_path / "demos")]):
        run = subprocess.run([sys.executable, "-m", "skilldsl.cli", *command, "--arm", str(broken)],
                             capture_output=True, text=True, timeout=300)
        assert run.returncode == 2 and f"{broken}:{line}:" in run.stderr, run.stderr
    assert not (tmp_path / "demos").exists() or not list((tmp_path / "demos").iterdir())
    (tmp_path / "ok").mkdir()
    user = _user_arm(tmp_path / "ok")
    assert _arm(None) is None and _arm("xarm6") is None
    assert _with_arm(EpisodeSpec("task", seed=3), _arm(str(user))).options == {"arm": str(user)}


def test_gripper_gap_and_travel_are_metres_between_the_fingers_whichever_way_the_joints_close():
    xarm, panda = load_robot("xarm6"), load_robot("panda")
    for arm in (xarm, panda):
        assert arm.gripper_gap(arm.gripper_open) == pytest.approx(arm.gripper_max_gap)
        assert arm.gripper_gap(arm.gripper_closed) == pytest.approx(0.0)
        assert arm.gripper_gap(arm.gripper_q(0.25)) == pytest.approx(0.25 * arm.gripper_max_gap)
        low, high = arm.gripper_range()
        assert (low, high) == (min(arm.gripper_open, arm.gripper_closed), max(arm.gripper_open, arm.gripper_closed))
    assert xarm.gripper_travel(0.083) == pytest.approx(0.85) and panda.gripper_travel(0.01) == pytest.approx(0.005)
    # the cell's thresholds, now in metres, are the joint-unit values the xArm6 was tuned with
    config = RobotConfig()
    assert xarm.gripper_travel(config.release_margin) == pytest.approx(0.05, rel=1e-12)
    assert xarm.gripper_travel(config.squeeze_gap) == pytest.approx(0.02, rel=1e-12)


def test_eval_passes_the_arm_to_the_campaigns_that_run_in_their_own_cell(monkeypatch):
    from skilldsl.assembly import campaign as peg_ring
    from skilldsl.cli.eval import _with_arm
    from skilldsl.wiping.experiments import build_specs, spec_from_options

    arm = str(ROBOTS_DIR / "panda.yaml")
    wiping = _with_arm(build_specs("tasks/wipe_table.task", episodes=0)[0], arm)
    assert spec_from_options(wiping.options)[0].arm == arm
    seen = {}

    def campaign(name, task, trials, seed, record=None, max_time=None, arm=None):
        seen.update(name=name, arm=arm)
        return name, []

    monkeypatch.setattr(peg_ring, "learning_run", campaign)
    peg_ring.episode(_with_arm({"variant": "bls", "task": "tasks/peg_ring.task", "trials": 1, "seed": 0}, arm))
    assert seen == {"name": "bls", "arm": arm}
