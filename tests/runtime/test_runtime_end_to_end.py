"""Whole runs: task file -> load -> compile -> tick on the kinematic robot, through the library and the CLI.

Tiny synthetic skills keep this fast: PICK-like analytic demonstrations (the gripper closes at the end) and
the same motions with the gripper kept closed (carrying), each learned by a DMP with 10 basis functions.
"""

import json
import shutil

import numpy as np
import pytest
from analytic_demos import make_demos, write_skill

import skilldsl
from skilldsl.cli import main
from skilldsl.demos import Trajectory
from skilldsl.robot.kinematic import KinematicRobot

TASK = """\
task pick_place
marker cup = 3
marker box = 7
param lift: number = 10 cm
skill pick { path: "skills/pick", encoder: dmp }
skill place { path: "skills/carry", encoder: dmp }
tree {
  sequence memory "main" {
    look(cup, box)
    retry(3) { skill pick(goal = pose(cup).rotate(x, 180 deg)) }
    condition holding()
    skill place(goal = pose(box).offset_world(0, 0, lift).rotate(x, 180 deg))
    gripper open
    home
  }
}
"""
SCENE = """\
home: {position: [0.3, -0.1, 0.2], rpy_deg: [180, 0, 0]}
markers:
  3: {position: [0.45, 0.10, 0.05], rpy_deg: [0, 0, 0], graspable: true}
  7: {position: [0.30, -0.10, 0.0]}
"""
SKILL_YAML = "name: pick\nencoder: dmp\nencoders:\n  dmp: {n_basis: 10}\n"


@pytest.fixture(scope="module")
def workspace(tmp_path_factory):
    root = tmp_path_factory.mktemp("e2e")
    demos = make_demos(3)
    write_skill(root / "skills" / "pick", demos, SKILL_YAML)
    closed = [Trajectory(d.t, d.position, d.quaternion, np.zeros(len(d))) for d in demos]
    write_skill(root / "skills" / "carry", closed, SKILL_YAML.replace("pick", "carry"))
    (root / "pick_place.task").write_text(TASK)
    (root / "scene.yaml").write_text(SCENE)
    assert main(["fmt", str(root / "pick_place.task"), "--to", "yaml", "-o", str(root / "pick_place.yaml")]) == 0
    return root


def run_kinematic(workspace, args):
    return main(["run", str(workspace / "pick_place.task"), "--robot", "kinematic", *args])


@pytest.mark.parametrize("syntax", ["task", "yaml"])
def test_library_run_carries_the_cup_to_the_box(workspace, syntax):
    robot = KinematicRobot(workspace / "scene.yaml")
    result = skilldsl.run_task(workspace / f"pick_place.{syntax}", robot=robot)
    assert result.status == "SUCCESS", result.outcomes
    assert [o.node.split("/")[-1] for o in result.skills()] == ["pick", "place"]
    assert all(o.status == "SUCCESS" for o in result.skills())
    cup = robot.observe_markers()[3].pose.position
    # put down 10 cm above the box tag, give or take where in the closing fingers it was caught
    assert cup == pytest.approx([0.30, -0.10, 0.10], abs=0.025)
    assert not robot.holding()


def test_parameters_from_the_library_and_the_command_line(workspace):
    robot = KinematicRobot(workspace / "scene.yaml")
    result = skilldsl.run_task(workspace / "pick_place.task", robot=robot, params={"lift": 0.2})
    high = robot.observe_markers()[3].pose.position[2]
    robot = KinematicRobot(workspace / "scene.yaml")
    assert skilldsl.run_task(workspace / "pick_place.task", robot=robot, params={"lift": "5 cm"}).succeeded
    low = robot.observe_markers()[3].pose.position[2]
    assert result.succeeded and high - low == pytest.approx(0.15, abs=1e-3)  # same grasp, goals 15 cm apart


def test_a_hidden_marker_fails_the_skill_with_not_visible(workspace):
    task = skilldsl.load_task(workspace / "pick_place.task")
    robot = KinematicRobot(workspace / "scene.yaml")
    robot.set_marker_visible(7, False)
    result = skilldsl.run_task(task, robot=robot)
    assert result.status == "FAILURE"
    look = result.outcomes[0]
    assert look.node.endswith("/look") and look.status == "FAILURE" and "marker 'box' not visible" in look.message
    assert robot.tcp_pose() == robot.home_pose  # nothing moved


def test_cli_run_prints_skill_outcomes_and_exits_with_the_tree_status(workspace, capsys):
    trace = workspace / "trace.jsonl"
    code = run_kinematic(workspace, ["--scene", str(workspace / "scene.yaml"), "--trace", str(trace)])
    out = capsys.readouterr().out
    assert code == 0
    assert "pick" in out and "place" in out and "task pick_place: SUCCESS" in out
    events = [json.loads(line) for line in trace.read_text().splitlines()]
    assert events[-1]["event"] == "summary" and events[-1]["status"] == "SUCCESS"


def test_cli_run_failure_json_and_bad_input(workspace, capsys, tmp_path):
    hidden = tmp_path / "hidden.yaml"
    hidden.write_text(SCENE.replace("7: {position: [0.30, -0.10, 0.0]}",
                                    "7: {position: [0.30, -0.10, 0.0], visible: false}"))
    code = run_kinematic(workspace, ["--scene", str(hidden), "--json"])
    assert code == 1
    result = json.loads(capsys.readouterr().out)
    assert result["status"] == "FAILURE" and "not visible" in result["outcomes"][0]["message"]
    assert run_kinematic(workspace, ["--param", "lfit=3"]) == 2
    assert "did you mean 'lift'" in capsys.readouterr().err
    bad = tmp_path / "bad.task"
    bad.write_text(TASK.replace("skill pick(goal", "skill pikc(goal"))
    assert main(["run", str(bad), "--robot", "kinematic"]) == 2
    err = capsys.readouterr().err
    assert "bad.task:10:" in err and "pikc" in err and "Traceback" not in err
    assert run_kinematic(workspace, ["--scene", str(tmp_path / "none.yaml")]) == 2


def test_cli_run_time_limit_and_interrupt(workspace, capsys, monkeypatch):
    assert run_kinematic(workspace, ["--scene", str(workspace / "scene.yaml"), "--max-time", "1"]) == 1
    assert "time limit of 1 s reached" in capsys.readouterr().out

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr("skilldsl.launch.run.Run.tick", interrupted)
    assert main(["run", str(workspace / "pick_place.task")]) == 130


@pytest.mark.parametrize("fmt, marker", [("ascii", "-->"), ("unicode", "pick"), ("dot", "digraph")])
def test_cli_show_text_formats(workspace, capsys, fmt, marker):
    assert main(["show", str(workspace / "pick_place.task"), "--format", fmt]) == 0
    out = capsys.readouterr().out
    assert marker in out and "place" in out


def test_cli_show_png(workspace, tmp_path, monkeypatch):
    out = tmp_path / "tree.png"
    if shutil.which("dot"):  # graphviz is installed by .ci/run
        assert main(["show", str(workspace / "pick_place.task"), "--format", "png", "-o", str(out)]) == 0
        assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    monkeypatch.setattr("shutil.which", lambda name: None)
    assert main(["show", str(workspace / "pick_place.task"), "--format", "png", "-o", str(out)]) == 2
    assert main(["show", str(workspace / "pick_place.task"), "--format", "png"]) == 2


def test_cli_run_on_the_pybullet_cell_goes_through_perception(workspace, capsys):
    # the empty cell has no tags: the task fails at its first look, as a blind run must, and exits 1
    code = main(["run", str(workspace / "pick_place.task"), "--robot", "pybullet", "--max-time", "5"])
    out = capsys.readouterr().out
    assert code == 1 and "not visible" in out and "on the pybullet robot" in out


def test_cli_run_says_when_a_skill_trains_on_first_use(workspace, capsys):
    assert run_kinematic(workspace, ["--scene", str(workspace / "scene.yaml")]) == 0  # both models trained
    capsys.readouterr()
    shutil.rmtree(workspace / "skills" / "carry" / "models")
    assert run_kinematic(workspace, ["--scene", str(workspace / "scene.yaml")]) == 0
    err = capsys.readouterr().err
    assert "skill place: training dmp on first use" in err and "skill pick" not in err
    assert run_kinematic(workspace, ["--scene", str(workspace / "scene.yaml")]) == 0
    assert "training" not in capsys.readouterr().err
