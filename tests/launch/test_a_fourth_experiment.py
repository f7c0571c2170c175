"""The closing test of the one run path: a fourth experiment, stacking one block on another, is a scene file, a
task file and a scorer in a plugin (tests/launch/fourth_experiment), and nothing else: no line of skilldsl's
command line, API or evaluation package knows it, yet `skilldsl check`, `skilldsl run` and `skilldsl.run_task`
take it like the shipped experiments, scorer's verdict included."""

from __future__ import annotations

import json
import shutil
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from skilldsl import api
from skilldsl.cli import main
from skilldsl.demos import load_demo, save_demo

ROOT = Path(__file__).resolve().parents[2]
EXPERIMENT = Path(__file__).parent / "fourth_experiment"
#: the example skill's analytic demonstrations (straight minimum-jerk reaches, the gripper open)
REACHES = ROOT / "tasks" / "examples" / "skills" / "reach" / "demos"


@pytest.fixture(scope="module")
def experiment(tmp_path_factory) -> Path:
    """The experiment's folder, with its two skills taught: ``reach`` (the gripper open) and ``carry`` (the
    same reaches, the gripper closed on what it holds)."""
    folder = tmp_path_factory.mktemp("fourth") / "experiment"
    shutil.copytree(EXPERIMENT, folder)
    for name, gripper in (("reach", 1.0), ("carry", 0.0)):
        skill = folder / "skills" / name
        (skill / "demos").mkdir(parents=True)
        (skill / "skill.yaml").write_text(f"name: {name}\nencoder: gmr\ndemos: demos\nduration: 2.0\n")
        for demo in sorted(REACHES.glob("*.csv")):
            trajectory = load_demo(demo)
            save_demo(replace(trajectory, gripper=np.full(len(trajectory.t), gripper)), skill / "demos" / demo.name)
    return folder


def test_nothing_of_skilldsl_knows_the_fourth_experiment():
    names = ("stack_blocks", "blocks_stacked", "stacking")
    mentions = [path for path in (ROOT / "skilldsl").rglob("*.py") if any(n in path.read_text() for n in names)]
    assert mentions == []


def test_check_knows_its_task_and_its_scene(experiment, capsys):
    task, scene = experiment / "stack_blocks.task", experiment / "scenes" / "stack_blocks.yaml"
    assert main(["check", str(task), str(scene)]) == 0        # the task's import registers the scene's scorer
    assert capsys.readouterr().out.splitlines() == [f"{task}: ok", f"{scene}: ok (scene file)"]


def test_skilldsl_run_stacks_the_blocks_and_the_scorer_says_so(experiment, capsys):
    assert main(["run", str(experiment / "stack_blocks.task"), "--json"]) == 0, capsys.readouterr().err
    result = json.loads(capsys.readouterr().out)
    assert result["status"] == "SUCCESS"
    assert result["score"]["scorer"] == "blocks_stacked" and result["score"]["success"], result["score"]
    assert result["score"]["summary"] == "red rests on blue"


def test_run_task_scores_a_miss_the_tree_calls_a_success(experiment):
    # the fingers close 5 cm above the red block's top: nothing is carried, every motion succeeds
    result = api.run_task(experiment / "stack_blocks.task", robot="pybullet", params={"grasp": "5 cm"})
    assert result.status == "SUCCESS" and result.score.scorer == "blocks_stacked"
    assert not result.score.success and not result.passed
    assert result.score.summary.startswith("red is not on blue: off by 22.0 cm")
