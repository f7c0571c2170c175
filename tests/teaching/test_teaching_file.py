"""Teaching files: checked like task files (every error at its line and column), and the shipped ones say what the
study's teaching says (skilldsl.teaching.scenarios' poses)."""

from __future__ import annotations

import numpy as np
import pytest

from skilldsl.errors import UserError
from skilldsl.geometry import Pose
from skilldsl.lang.errors import TaskError
from skilldsl.lang.evaluate import evaluate
from skilldsl.teaching import scenarios
from skilldsl.teaching.demonstrator import TeachingEnvironment
from skilldsl.teaching.file import load_teaching
from skilldsl.teaching.path import between


class _Robot:
    home_pose = Pose([0.3, 0.0, 0.5], scenarios.DOWN)

    def tcp_pose(self):
        return Pose([0.35, 0.05, 0.3], scenarios.DOWN)


class _Truth(TeachingEnvironment):
    """The objects where a test puts them (the cell's ground truth stands in for them)."""

    def __init__(self, teaching, objects, drawn):
        super().__init__(teaching, _Robot(), drawn)
        self.objects = objects

    def marker_pose(self, name):
        return self.objects[name]


BOX = Pose([0.42, 0.13, 0.0], [0.0, 0.0, np.sin(0.2), np.cos(0.2)])
CONTAINER = Pose([0.35, -0.1, 0.0], [0.0, 0.0, np.sin(-0.4), np.cos(-0.4)])


@pytest.mark.parametrize("skill", scenarios.SKILLS)
def test_the_shipped_teaching_files_demonstrate_the_studys_poses(skill):
    teaching = scenarios.shipped_teaching(skill)
    assert teaching.count == scenarios.STUDY_COUNTS[skill] and teaching.stream == scenarios.SKILLS.index(skill)
    env = _Truth(teaching, {"container": CONTAINER, "drop_box": BOX},
                 {"duration": 10.0, "approach": 0.1, "bow": 0.02, "tilt": 112.0})
    goal = evaluate(teaching.stages[-1].keyframes[-1], env)
    expected = {"pick": CONTAINER * scenarios.GRASP_IN_CONTAINER, "place": scenarios.align_pose(BOX),
                "place_release": scenarios.release_pose(BOX), "pour": scenarios.pour_pose(BOX, 112.0)}[skill]
    distance, angle = goal.distance_to(expected)
    assert distance < 1e-12 and angle < 1e-6
    if skill != "pick":        # the others start holding the container at the grasp
        grasp = evaluate(teaching.params["grasp"], env)
        assert grasp.distance_to(CONTAINER * scenarios.GRASP_IN_CONTAINER)[0] < 1e-12
    if skill == "pour":
        assert teaching.vary["tilt"].a == scenarios.POUR_TILT_DEG and teaching.vary["tilt"].b == \
            scenarios.POUR_TILT_SPREAD_DEG


def test_a_keyframe_between_two_poses_is_pushed_sideways_and_up_and_turned_its_own_share():
    a = Pose([0.3, 0.0, 0.2], scenarios.DOWN)
    b = Pose([0.5, 0.0, 0.2], Pose(np.zeros(3), scenarios.DOWN).rotated([0, 0, 1], np.pi / 2, "world").quaternion)
    mid = between(a, b, at=0.25, turn=0.5, bow=0.01, lift=0.02)
    assert np.allclose(mid.position, [0.35, 0.01, 0.22])                   # bow: horizontal, across a -> b
    assert mid.distance_to(a)[1] == pytest.approx(45.0)


def _write(tmp_path, text: str):
    path = tmp_path / "teaching.yaml"
    path.write_text(text)
    return path


GOOD = """skill: nudge
scene: random
vary:
  duration: {uniform: [3 s, 4 s]}
params:
  goal: "pose(container).offset(0, 0, 0.055).rotate(x, 180 deg)"
demonstration:
  duration: duration
  path:
    - {through: [start, goal]}
"""


def test_a_good_file_loads_with_its_defaults(tmp_path):
    teaching = load_teaching(_write(tmp_path, GOOD))
    assert teaching.skill == "nudge" and teaching.attempts == 5 and teaching.stream == 0
    assert teaching.objects == ("container", "drop_box") and teaching.dwell is None


@pytest.mark.parametrize("change, where, message", [
    (("pose(container)", "pose(contaner)"), (6, 15), "unknown parameter or marker 'contaner'"),
    (("duration: duration", "duration: 5 cm"), (8, 13), "the duration must be a time, not a length"),
    (("[3 s, 4 s]", "[4 s, 3 s]"), (4, 23), "the low end 4 is above the high end 3"),
    (("[3 s, 4 s]", "[3 s, 4 cm]"), (4, 29), "a length where the other end is a time"),
    (("through: [start, goal]", "through: [start, 0.5]"), (10, 25), "a keyframe must be a pose, not a number"),
    (("skill: nudge", "skill: nudge\nsetp: []"), (2, 1), "unknown teaching key"),
    (("scene: random", "scene: no_such.yaml"), (2, 8), "scene file not found"),
])
def test_every_mistake_is_reported_where_it_is(tmp_path, change, where, message):
    path = _write(tmp_path, GOOD.replace(*change))
    with pytest.raises(UserError) as caught:
        load_teaching(path)
    error = caught.value
    located = error.diagnostics[0].span if isinstance(error, TaskError) else error
    assert (located.line, located.column) == where and message in str(error)


def test_checks_name_objects_of_the_scene(tmp_path):
    path = _write(tmp_path, GOOD + "success:\n  - lifted: cup\n")
    with pytest.raises(UserError, match=r"the scene has no object 'cup' \(it has: container, drop_box\)"):
        load_teaching(path)
    path = _write(tmp_path, GOOD.replace("params:", "markers: {container: 1}\nparams:"))
    with pytest.raises(UserError, match="already the name of an object of the scene"):
        load_teaching(path)


def test_check_knows_teaching_files(tmp_path, capsys):
    from skilldsl.cli import main

    good = _write(tmp_path, GOOD)
    assert main(["check", str(good)]) == 0 and "ok" in capsys.readouterr().out
    bad = tmp_path / "bad.teaching.yaml"
    bad.write_text(GOOD.replace("pose(container)", "pose(contaner)"))
    assert main(["check", str(bad)]) == 2
    assert f"{bad}:6:15: error: unknown parameter or marker 'contaner'" in capsys.readouterr().err


def test_stage_shares_must_add_up(tmp_path):
    two = GOOD.replace("    - {through: [start, goal]}\n", "    - {through: [start, goal], share: 0.7}\n"
                                                             "    - {through: [goal, start], share: 0.4}\n")
    with pytest.raises(UserError, match="shares add up to 1.1") as error:
        load_teaching(_write(tmp_path, two))
    assert error.value.line == 10
    assert len(load_teaching(_write(tmp_path, two.replace(", share: 0.4", ""))).stages) == 2


def test_a_scene_variant_moves_each_object_within_its_bounds_and_a_seed_gives_one_variant():
    from skilldsl.scenes.spec import ObjectSpec, SceneSpec
    from skilldsl.scenes.variation import ObjectVariation, varied

    scene = SceneSpec("cell", (ObjectSpec("cup", "cup", (0.36, -0.12), 10.0, 1, particles=4),
                               ObjectSpec("block", "block", (0.42, 0.12), 0.0, 2, size=(0.09, 0.09, 0.05))),
                      variation={"cup": ObjectVariation(0.03, 0.02, 20.0)})
    variants = [varied(scene, seed, particles=0) for seed in range(50)]
    cups = np.array([(v.objects[0].xy[0], v.objects[0].xy[1], v.objects[0].yaw_deg) for v in variants])
    assert np.all(np.abs(cups - [0.36, -0.12, 10.0]) <= [0.03, 0.02, 20.0]) and cups.std(axis=0).min() > 0.005
    assert all(v.objects[1] == scene.objects[1] for v in variants)           # the block stays where it is
    assert all(v.objects[0].particles == 0 for v in variants) and variants[3].name == "cell-3"
    assert varied(scene, 3) == varied(scene, 3) != varied(scene, 4)
    assert SceneSpec.from_dict(scene.to_dict()) == scene                     # the variation round-trips
