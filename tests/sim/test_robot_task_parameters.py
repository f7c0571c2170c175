"""A robot file's ``task_parameters`` (docs/robots.md): a task declaring one of those parameters takes the robot's
value instead of its own default, ``--param`` wins over both, other tasks are untouched, and a value that does not
suit the task's parameter is the robot file's located error."""

import subprocess
import sys
from pathlib import Path

import pytest

import skilldsl
from skilldsl import api
from skilldsl.errors import UserError
from skilldsl.sim.description import ROBOTS_DIR, load_robot

ROOT = Path(__file__).resolve().parents[2]
TASK = """\
task settle_then_home
param settle: number = 1 s
param unused: number = 3
tree {
    sequence memory {
        wait(settle)
        home(duration = 2 s)
    }
}
"""


def _robot_file(tmp_path: Path, parameters: str) -> Path:
    """The shipped xArm6 file with ``parameters`` appended (its URDF is a pybullet_data path)."""
    path = tmp_path / "myarm.yaml"
    path.write_text((ROBOTS_DIR / "xarm6.yaml").read_text().replace("name: xarm6", "name: myarm")
                    + "task_parameters:\n" + parameters)
    return path


@pytest.fixture
def task(tmp_path):
    (tmp_path / "settle.task").write_text(TASK)
    return skilldsl.load_task(tmp_path / "settle.task")


def test_the_robot_files_value_replaces_the_tasks_default(tmp_path, task):
    arm = _robot_file(tmp_path, "  settle: 2500 ms\n  not_in_this_task: 7\n")
    assert api.compile(task).params["settle"] == pytest.approx(1.0)
    assert api.compile(task, arm=arm).params["settle"] == pytest.approx(2.5)
    assert api.compile(task, arm=arm).params["unused"] == 3


def test_the_users_value_wins_over_the_robot_files(tmp_path, task):
    arm = _robot_file(tmp_path, "  settle: 2.5\n")
    assert api.compile(task, params={"settle": "4 s"}, arm=arm).params["settle"] == pytest.approx(4.0)
    assert api.compile(task, params={"settle": 0.5}, arm=arm).params["settle"] == pytest.approx(0.5)


def test_a_value_that_does_not_suit_the_parameter_is_the_robot_files_error_at_its_line(tmp_path, task):
    arm = _robot_file(tmp_path, "  settle: 2 m\n")
    line = arm.read_text().splitlines().index("  settle: 2 m") + 1
    with pytest.raises(UserError) as caught:
        api.compile(task, arm=arm)
    error = caught.value
    assert (error.path, error.line, error.column) == (str(arm), line, 11)
    assert "task_parameters.settle" in error.message and "settle_then_home" in error.message


def test_the_schema_refuses_a_parameter_name_the_language_cannot_have(tmp_path):
    arm = _robot_file(tmp_path, "  2fast: 1\n")
    with pytest.raises(UserError, match="task_parameters"):
        load_robot(arm)


def test_the_run_command_takes_the_arms_values_on_pybullet_only(tmp_path):
    (tmp_path / "settle.task").write_text(TASK)
    arm = _robot_file(tmp_path, "  settle: 2 m\n")   # refused if it is read
    command = [sys.executable, "-m", "skilldsl.cli", "run", str(tmp_path / "settle.task")]
    refused = subprocess.run([*command, "--robot", "pybullet", "--arm", str(arm)], capture_output=True, text=True)
    assert refused.returncode == 2 and f"{arm}:" in refused.stderr and "Traceback" not in refused.stderr
    overridden = subprocess.run([*command, "--robot", "pybullet", "--arm", str(arm), "--param", "settle=0.2 s",
                                 "--max-time", "5"], capture_output=True, text=True)
    assert overridden.returncode == 0, overridden.stderr
    kinematic = subprocess.run([*command, "--max-time", "5"], capture_output=True, text=True)
    assert kinematic.returncode == 0, kinematic.stderr


def test_the_panda_slows_wipe_tables_reach_and_the_xarm6_keeps_the_tasks_default():
    task = skilldsl.load_task(ROOT / "tasks" / "wipe_table.task")
    assert api.compile(task, arm="panda").params["reach_time"] > 1.0
    assert api.compile(task, arm="xarm6").params["reach_time"] == 1.0
