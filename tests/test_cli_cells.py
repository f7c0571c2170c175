"""Tasks whose plugin brings its own simulated cell, and the --disturb flag of `skilldsl run`."""

from pathlib import Path

from skilldsl import api
from skilldsl.cli import main

TASKS = Path(__file__).resolve().parents[1] / "tasks"


def test_a_plugin_task_finds_its_cell_and_a_plain_task_does_not():
    assert api.cell_runner(api.load_task(TASKS / "wipe_table.task")) is not None
    assert api.cell_runner(api.load_task(TASKS / "wipe_table.yaml")) is not None
    assert api.cell_runner(api.load_task(TASKS / "pour_drink.task")) is None


def test_disturb_on_a_task_without_such_a_cell_is_invalid_input(capsys):
    assert main(["run", str(TASKS / "pour_drink.task"), "--disturb", "at=1,duration=1,force=10"]) == 2
    assert "--disturb needs a task whose simulated cell injects disturbances" in capsys.readouterr().err


def test_malformed_disturbance_is_invalid_input(capsys):
    assert main(["run", str(TASKS / "wipe_table.task"), "--disturb", "at=x"]) == 2
    err = capsys.readouterr().err
    assert "--disturb" in err and "Traceback" not in err


def test_own_cell_tasks_refuse_the_kinematic_robot(capsys):
    assert main(["run", str(TASKS / "wipe_table.task"), "--robot", "kinematic"]) == 2
    assert "runs in its own simulated cell" in capsys.readouterr().err


def test_a_wiping_area_too_small_for_its_parts_is_the_task_s_error(capsys):
    # one row 8 cm wide cannot hold twelve parts 3 cm apart: the task's parameters are wrong, said before motion
    assert main(["run", str(TASKS / "wipe_table.task"), "--param", "rows=1"]) == 2
    err = capsys.readouterr().err
    assert "wipe_table.task: error: cannot place 12 parts" in err and "more rows" in err and "Traceback" not in err
