"""The main job end to end: POUR_DRINK on the PyBullet xArm6 with goals from ArUco perception.

* the README's first command, ``skilldsl run tasks/pour_drink.task``, on a fresh copy of the task and the
  skills (no trained models): it trains what is missing, prints each skill's outcome and succeeds;
* the same episode scored from ground truth (container lifted between the fingers, aligned upright over
  the box, at least 80% of the particles in the box);
* a blind camera (all-black frames) makes the task fail with "marker not visible" before anything moves;
  covered for the first 1.5 s, it fails the plain task and the robust one looks again and succeeds;
* the task files' goal expressions, evaluated on the true tag poses, are the teacher's grasp, align and
  pour poses (:mod:`skilldsl.teaching.scenarios`), and the .task and .yaml files are the same task.

About 1 minute in all on one core (three episodes of ~45 s robot time at >= 10x real time, plus training).
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
TASK = ROOT / "tasks" / "pour_drink.task"
SKILLS = ("pick", "place", "pour")


def _fresh_checkout(tmp_path: Path) -> Path:
    """tasks/pour_drink.task and the three skill folders (settings and demonstrations only) under tmp_path."""
    (tmp_path / "tasks").mkdir()
    shutil.copy(TASK, tmp_path / "tasks" / TASK.name)
    for skill in SKILLS:
        source, target = ROOT / "skills" / skill, tmp_path / "skills" / skill
        target.mkdir(parents=True)
        shutil.copy(source / "skill.yaml", target / "skill.yaml")
        shutil.copytree(source / "demos", target / "demos")
    return tmp_path / "tasks" / TASK.name


def test_main_job_trains_what_is_missing_and_succeeds(tmp_path):
    task = _fresh_checkout(tmp_path)
    done = subprocess.run([sys.executable, "-m", "skilldsl.cli", "run", str(task), "--robot", "pybullet"],
                          capture_output=True, text=True, timeout=170, cwd=tmp_path)
    assert done.returncode == 0, done.stdout + done.stderr
    lines = done.stdout.splitlines()
    for skill in SKILLS:
        assert any(line.split()[:2] == [skill, "SUCCESS"] for line in lines), done.stdout
        assert (tmp_path / "skills" / skill / "models").is_dir()     # trained on first use
    assert "task pour_drink: SUCCESS" in done.stdout
    assert "training" in done.stderr


def test_pour_drink_scored_from_ground_truth_succeeds():
    from skilldsl.api import load_task
    from skilldsl.evaluation.episode import run_scored
    from skilldsl.sim.scene import study_scenarios

    result = run_scored(load_task(TASK), study_scenarios()[1].to_dict(), seed=1)
    assert result["tree_status"] == "SUCCESS", result["tree_reason"]
    assert result["skill_success"] == {"pick": True, "place": True, "pour": True}, result["first_failure"]
    pour = next(r for r in result["runs"] if r["kind"] == "pour")
    assert pour["details"]["fraction_in_box"] >= 0.8
    assert result["collisions"] == 0
    # perception, not ground truth, gave the goals: their errors are small but not zero
    assert 0.0 < result["perception"]["position_mm_max"] < 5.0


def test_blind_camera_fails_with_marker_not_visible():
    from skilldsl.api import run_task
    from skilldsl.robot.base import CameraFrame
    from skilldsl.sim import PyBulletRobot
    from skilldsl.sim.scene import study_scenarios

    with PyBulletRobot(study_scenarios()[0], seed=0) as robot:
        camera = robot.camera
        real = camera.capture_frames

        def black(tcp_pose, count, time=0.0) -> list[CameraFrame]:
            return [CameraFrame(np.zeros_like(f.rgb), f.depth, f.intrinsics, f.camera_pose, f.time)
                    for f in real(tcp_pose, count, time)]

        camera.capture_frames = black
        start = robot.tcp_pose()
        result = run_task(TASK, robot=robot)
        assert result.status == "FAILURE"
        pick = result.skills()[0]
        assert pick.status == "FAILURE" and "not visible" in pick.message, pick.message
        assert len(result.skills()) == 1                  # nothing after PICK ran
        assert robot.tcp_pose().distance_to(start)[0] < 1e-3   # and the arm never moved


def test_the_robust_task_looks_again_after_the_camera_was_covered():
    from skilldsl.api import load_task
    from skilldsl.evaluation.episode import run_scored
    from skilldsl.scenes.disturbances import Occlusion
    from skilldsl.sim.scene import study_scenarios

    covered = Occlusion(0.0, 1.5)
    robust = run_scored(load_task(ROOT / "tasks" / "pour_drink_robust.task"), study_scenarios()[0].to_dict(), 0,
                        disturbances=[covered])
    assert robust["skill_success"] == {"pick": True, "place": True, "pour": True}, robust["first_failure"]
    assert robust["runs"][0]["start"] >= 1.5              # PICK started once the camera saw again
    plain = run_scored(load_task(TASK), study_scenarios()[0].to_dict(), 0, disturbances=[covered])
    assert not plain["skill_success"].get("pick") and "not visible" in plain["first_failure"]


def test_the_robust_task_puts_down_and_grasps_again_a_container_that_slipped_tilted_in_the_fingers():
    """The container turns 25 deg between the finger pads during PLACE: the plain tree (Algorithm 1) pours
    from a tilted hold and says SUCCESS over a failed PLACE; the robust tree sees the tilt in its depth image
    (held_tilt), puts the container down where it stood, grasps it again and completes the task."""
    from skilldsl.api import load_task
    from skilldsl.evaluation.episode import run_scored
    from skilldsl.scenes.disturbances import Slip
    from skilldsl.sim.scene import study_scenarios

    slip = Slip(18.0, 25.0)
    scene = study_scenarios()[0].to_dict()
    plain = run_scored(load_task(TASK), scene, 0, disturbances=[slip])
    place = next(r for r in plain["runs"] if r["kind"] == "place")
    assert plain["tree_status"] == "SUCCESS" and not place["success"]
    assert place["details"]["tilt_deg"] == pytest.approx(25.0, abs=3.0)     # the judge sees the slip's angle
    robust = run_scored(load_task(ROOT / "tasks" / "pour_drink_robust.task"), scene, 0, disturbances=[slip])
    picks = [r for r in robust["runs"] if r["kind"] == "pick"]
    assert len(picks) == 2 and all(r["success"] for r in picks)              # grasped again after the put-down
    assert robust["skill_success"] == {"pick": True, "place": True, "pour": True} and robust["collisions"] == 0
    assert robust["tree_status"] == "SUCCESS"


def test_the_robust_task_finds_a_container_at_the_table_side_from_a_side_pose():
    """A container at y = 0.24 m is out of view from the observation pose: the plain tree's PICK stops at once;
    the robust tree looks again, from home, then from the left side pose, and completes the task."""
    from skilldsl.api import load_task
    from skilldsl.evaluation.episode import run_scored
    from skilldsl.sim.scene import study_scenarios

    scene = study_scenarios()[0].to_dict()
    scene["objects"][0]["xy"] = [0.36, 0.24]
    plain = run_scored(load_task(TASK), scene, 0)
    assert "marker 'drink' not visible" in plain["first_failure"]
    robust = run_scored(load_task(ROOT / "tasks" / "pour_drink_robust.task"), scene, 0)
    assert robust["skill_success"] == {"pick": True, "place": True, "pour": True} and robust["collisions"] == 0
    assert robust["runs"][0]["start"] > 3.0        # three looks a second apart and home came first


def test_a_pour_beside_the_box_fails_the_robust_task_and_not_the_plain_one():
    """Aligned 12 cm beside the box (a wrong ``align_above``), the pour misses it: the plain tree (the study's
    Algorithm 1) reports SUCCESS, a false success; the robust one looks at the box, sees no particles in it
    and fails."""
    from skilldsl.api import load_task
    from skilldsl.evaluation.episode import run_scored
    from skilldsl.sim.scene import random_scene

    beside = {"align_above": np.array([0.0, 0.17, 0.22])}
    scene = random_scene(0).to_dict()
    plain = run_scored(load_task(TASK), scene, 1, params=beside)
    assert plain["tree_status"] == "SUCCESS" and not plain["skill_success"]["pour"], plain["first_failure"]
    robust = run_scored(load_task(ROOT / "tasks" / "pour_drink_robust.task"), scene, 1, params=beside)
    assert [r["kind"] for r in robust["runs"]][-1] == "pour" and not robust["skill_success"]["pour"]
    assert robust["tree_status"] == "FAILURE", robust["tree_reason"]
    assert "particles_in" in robust["tree_reason"] and "failed" in robust["tree_reason"]


@pytest.mark.parametrize("name", ["pour_drink", "pour_drink_robust"])
def test_task_and_yaml_are_the_same_task(name):
    from skilldsl.api import load_task
    from skilldsl.lang.format import to_task

    task, yaml = (load_task(ROOT / "tasks" / f"{name}.{ext}") for ext in ("task", "yaml"))
    assert to_task(task) == to_task(yaml)


def test_goal_expressions_are_the_teachers_frames():
    """The goals of pour_drink's three skill calls on the true tag poses are the poses the teacher used."""
    from skilldsl.api import compile as compile_task
    from skilldsl.api import load_task
    from skilldsl.nodes import SkillAction
    from skilldsl.nodes.context import RunContext
    from skilldsl.sim import PyBulletRobot, scoring
    from skilldsl.sim.scene import random_scene
    from skilldsl.sim.scoring import TruthRobot
    from skilldsl.teaching.scenarios import GRASP_IN_CONTAINER, align_pose, pour_pose

    task = load_task(TASK)
    compiled = compile_task(task)
    leaves = {n.binding.name: n for n in compiled.root.iterate() if isinstance(n, SkillAction)}
    with PyBulletRobot(random_scene(3, particles=0), seed=0) as robot:
        context = RunContext(TruthRobot(robot), params=dict(compiled.params), marker_ids=dict(task.marker_ids))
        container, box = scoring.object_pose(robot, "container"), scoring.object_pose(robot, "drop_box")
        expected = {"pick": container * GRASP_IN_CONTAINER, "place": align_pose(box), "pour": pour_pose(box)}
        for skill, pose in expected.items():
            distance, angle = leaves[skill].goal(context.environment()).distance_to(pose)
            assert distance < 1e-3 and angle < 0.5, (skill, distance, angle)
