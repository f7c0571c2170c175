"""`skilldsl run` takes every task down one path: the experiments' tasks run in their scenes, every option means
the same for every task, and the result line and JSON have one shape (with the scorer's verdict, if any)."""

import json
from pathlib import Path

import pytest

from skilldsl.cli import main

TASKS = Path(__file__).resolve().parents[1] / "tasks"


@pytest.mark.parametrize("task", ["wipe_table.task", "wipe_table.yaml", "peg_ring.task"])
def test_the_experiments_dry_run_in_their_scenes_on_the_kinematic_robot(task, capsys):
    code = main(["run", str(TASKS / task), "--robot", "kinematic", "--max-time", "3", "--json"])
    result = json.loads(capsys.readouterr().out)
    assert code in (0, 1) and result["score"] is None             # a dry run has no ground truth to score
    assert result["ticks"] > 1 and result["outcomes"]


def test_the_header_names_the_robot_and_the_scene(capsys):
    assert main(["run", str(TASKS / "peg_ring.task"), "--robot", "kinematic", "--max-time", "1"]) in (0, 1)
    assert capsys.readouterr().out.startswith("task peg_ring on the kinematic robot in scene peg_ring\n")


def test_param_is_typed_and_checked_for_every_task(capsys):
    assert main(["run", str(TASKS / "wipe_table.task"), "--robot", "kinematic", "--param", "rows=two"]) == 2
    err = capsys.readouterr().err
    assert "rows" in err and "Traceback" not in err
    assert main(["run", str(TASKS / "peg_ring.task"), "--robot", "kinematic", "--param", "estimate"]) == 2
    assert "--param" in capsys.readouterr().err


def test_a_malformed_disturbance_is_invalid_input_naming_the_field(capsys):
    assert main(["run", str(TASKS / "wipe_table.task"), "--disturb", "at=x,duration=1,force=3"]) == 2
    err = capsys.readouterr().err
    assert "error: --disturb 'at=x,duration=1,force=3': at: expected a number" in err and "Traceback" not in err


def test_the_kinematic_robot_refuses_disturbances_with_the_reason(capsys):
    assert main(["run", str(TASKS / "pour_drink.task"), "--robot", "kinematic",
                 "--disturb", "occlusion:at=0,duration=1"]) == 2
    assert "the kinematic robot applies no disturbances (occlusion)" in capsys.readouterr().err


def test_arm_on_the_kinematic_robot_is_invalid_input(capsys):
    assert main(["run", str(TASKS / "peg_ring.task"), "--robot", "kinematic", "--arm", "panda"]) == 2
    assert "the kinematic robot has none" in capsys.readouterr().err


def test_a_scene_whose_parts_do_not_fit_is_the_scene_s_error(tmp_path, capsys):
    scene = (TASKS / "scenes" / "wipe_table.yaml").read_text().replace("across: [-0.03, 0.19]", "across: [0, 0.01]")
    (tmp_path / "narrow.yaml").write_text(scene)
    assert main(["run", str(TASKS / "wipe_table.task"), "--scene", str(tmp_path / "narrow.yaml")]) == 2
    err = capsys.readouterr().err
    assert "narrow.yaml: error: invalid PyBullet scene: scene 'wipe_table': cannot place 12 parts 0.03 m apart in " \
           "the region of scatter group 'part'" in err
    assert "Traceback" not in err
