"""Scene files (docs/scenes.md): one format for both robots, checked against its schema with located errors.

Round trips: scene data -> built PyBullet world -> tags perceived by the wrist camera where the file put them
(and where the kinematic robot shows them); random scenes -> YAML file -> the same data; the study's
scenario files hold the study layout.
"""

import json
import subprocess
import sys
from pathlib import Path

import jsonschema
import numpy as np
import pytest
import yaml

from skilldsl.errors import UserError
from skilldsl.files.datafile import schema
from skilldsl.robot.kinematic import KinematicRobot
from skilldsl.scenes.file import load_scene_file
from skilldsl.scenes.kinematic import kinematic_scene
from skilldsl.scenes.load import default_scene, load_scene
from skilldsl.scenes.spec import ObjectSpec, SceneSpec
from skilldsl.scenes.study import pour_scene, random_scene, study_scenarios
from skilldsl.sim.robot import PyBulletRobot

ROOT = Path(__file__).resolve().parents[2]
SHIPPED_SCENES = sorted([*(ROOT / "tasks" / "scenes").glob("*.yaml"),
                         *(ROOT / "tasks" / "examples" / "scenes").glob("*.yaml")])
SEQUENCE = ROOT / "tasks" / "examples" / "sequence.task"


def test_the_scenario_files_hold_the_study_layout():
    expected = [
        pour_scene("scenario1", (0.34, 0.16), (0.42, -0.14)),
        pour_scene("scenario2", (0.40, -0.17), (0.36, 0.15)),
        pour_scene("scenario3", (0.30, 0.05), (0.50, -0.02), box_yaw_deg=90.0),
        pour_scene("scenario4", (0.46, 0.14), (0.32, -0.18), cup_yaw_deg=20.0, box_yaw_deg=-20.0),
    ]
    assert study_scenarios() == expected
    assert [o.particles for s in study_scenarios(particles=5) for o in s.objects] == [5, 0] * 4


@pytest.mark.parametrize("path", SHIPPED_SCENES, ids=[p.name for p in SHIPPED_SCENES])
def test_shipped_scene_files_are_valid_against_the_schema(path):
    jsonschema.Draft202012Validator.check_schema(schema("scene"))
    jsonschema.validate(json.loads(json.dumps(yaml.safe_load(path.read_text()))), schema("scene"))
    spec = load_scene_file(path)
    assert spec.objects or spec.scatter


@pytest.mark.parametrize("seed", [0, 7])
def test_random_scene_data_round_trips_through_a_checked_file(tmp_path, seed):
    path = tmp_path / "random.yaml"
    path.write_text(yaml.safe_dump(json.loads(json.dumps(random_scene(seed).to_dict()))))
    assert load_scene_file(path) == random_scene(seed)


def _user_scene(folder: Path) -> Path:
    """A scene with one object of every kind of tag placement: a container's tab, a block's top face, a
    cylinder's tag placed by hand and smaller, a table spot and a free marker; plus a URDF beside it."""
    (folder / "crate.urdf").write_text(
        '<robot name="crate"><link name="base"><inertial><mass value="0.2"/><inertia ixx="1e-3" iyy="1e-3" '
        'izz="1e-3" ixy="0" ixz="0" iyz="0"/></inertial><collision><origin xyz="0 0 0.03"/><geometry><box '
        'size="0.08 0.08 0.06"/></geometry></collision><visual><origin xyz="0 0 0.03"/><geometry><box '
        'size="0.08 0.08 0.06"/></geometry></visual></link></robot>')
    path = folder / "scene.yaml"
    path.write_text("""\
name: user
objects:
  - {name: mug, kind: cup, xy: [0.32, 0.12], yaw_deg: 15, marker_id: 1, particles: 4}
  - {name: brick, kind: block, size: [0.06, 0.06, 0.04], xy: [0.42, -0.12], yaw_deg: -30, marker_id: 5}
  - name: can
    kind: cylinder
    radius: 0.03
    height: 0.08
    xy: [0.30, -0.05]
    marker_id: 6
    tag: {position: [0, 0, 0.08], rpy_deg: [0, 0, 45], size_m: 0.025}
  - name: crate
    kind: urdf
    file: crate.urdf
    xy: [0.45, 0.12]
    mass: 0
    marker_id: 7
    tag: {position: [0, 0, 0.06]}
spots:
  - {name: corner, xy: [0.50, 0.0], marker_id: 12, yaw_deg: 30}
markers:
  20: {position: [0.24, 0.20, 0.0], rpy_deg: [0, 0, 0]}
""")
    return path


def test_a_user_scene_is_perceived_where_the_file_put_its_tags(tmp_path):
    spec = load_scene_file(_user_scene(tmp_path), robot="pybullet")
    expected = KinematicRobot(spec).markers
    assert set(expected) == {1, 5, 6, 7, 12, 20}
    robot = PyBulletRobot(spec, seed=0)
    try:
        seen = robot.observe_markers()
        sizes = robot.scene.marker_sizes()
    finally:
        robot.close()
    assert sizes[6] == 0.025 and sizes[1] == 0.03
    assert set(seen) == set(expected)
    for marker_id, marker in expected.items():
        error = np.linalg.norm(seen[marker_id].pose.position - marker.pose.position)
        assert error < 0.006, (marker_id, error)
        angle = (seen[marker_id].pose.rotation.inv() * marker.pose.rotation).magnitude()
        assert np.degrees(angle) < 8.0, (marker_id, np.degrees(angle))


def test_the_kinematic_robot_carries_a_container_from_its_grasp_point():
    spec = SceneSpec("one", (ObjectSpec("mug", "cup", (0.4, 0.0), 0.0, 1),))
    marker = KinematicRobot(spec).markers[1]
    # the grasp point is on the cup's axis, 60 % up its 9 cm
    assert marker.graspable and np.allclose(marker.grasp_position(), [0.4, 0.0, 0.054], atol=1e-9)
    assert kinematic_scene(SceneSpec("two", (ObjectSpec("b", "box", (0.4, 0.0), 0.0, 2),)))["markers"][2].get(
        "graspable") is None


BROKEN = [
    ("objects:\n  - {name: a, kind: mug, xy: [0.3, 0]}\n", 2, 21, "'mug' is not one of"),
    ("objects:\n  - name: a\n    kind: cup\n    xy: [0.3, 0]\n    colour: [1, 0, 0, 1]\n", 5, 5,
     "objects[0].colour: unknown scene key"),
    ("markers:\n  one: {position: [0, 0, 0]}\n", 2, 3, "marker ids are integers"),
    ("objects:\n  - {name: a, kind: block, xy: [0.3, 0]}\n", 2, 5, "'size' is missing"),
    ("objects:\n  - {name: a, kind: cup, xy: [0.3, 0], marker_id: 4}\nspots:\n  - {name: b, xy: [0, 0], "
     "marker_id: 4}\n", 4, 38, "tag 4 is already used at line 2"),
    ("objects:\n  - {name: a, kind: cup, xy: [0.3, 0]}\n  - {name: a, kind: box, xy: [0.5, 0]}\n", 3, 12,
     "name 'a' is already used"),
    ("objects:\n  - {name: a, kind: urdf, file: nope.urdf, xy: [0.3, 0]}\n", 2, 33, "file 'nope.urdf' not found"),
    ("objects:\n  - {name: a, kind: box, xy: [0.3, 0.1], particles: 3}\n", 2, 53, "only containers"),
    ("objects:\n  - {name: a, kind: cup, xy: [0.3]}\n", 2, 30, "is too short"),
    ("objects: [\n", 2, 1, "not valid YAML"),
    ("- just a list\n", 1, 1, "holds a mapping"),
]


@pytest.mark.parametrize("text, line, column, message", BROKEN, ids=[b[3] for b in BROKEN])
def test_broken_scene_files_get_located_errors(tmp_path, text, line, column, message):
    path = tmp_path / "broken.yaml"
    path.write_text(text)
    with pytest.raises(UserError, match=message.replace("[", r"\[")) as caught:
        load_scene_file(path)
    assert (caught.value.path, caught.value.line, caught.value.column) == (str(path), line, column)


def test_the_cell_refuses_what_only_the_kinematic_robot_can_do(tmp_path):
    path = tmp_path / "dry.yaml"
    path.write_text("markers:\n  3: {position: [0.4, 0, 0.05], graspable: true}\nwrench: [0, 0, 1, 0, 0, 0]\n")
    assert KinematicRobot(path).wrench()[2] == 1.0
    with pytest.raises(UserError, match="applies only to --robot kinematic") as caught:
        load_scene(str(path), robot="pybullet")
    assert (caught.value.line, caught.value.column) == (3, 1)


def test_examples_find_the_scene_beside_them_and_the_cli_reports_a_broken_one(tmp_path):
    import skilldsl

    task = skilldsl.load_task(SEQUENCE)
    assert default_scene(task).name == "examples"
    assert default_scene("pour_drink") == study_scenarios()[0]
    broken = tmp_path / "broken.yaml"
    broken.write_text("objects:\n  - {name: a, kind: mug, xy: [0.3, 0]}\n")
    run = subprocess.run([sys.executable, "-m", "skilldsl.cli", "run", str(SEQUENCE),
                          "--robot", "kinematic", "--scene", str(broken)], capture_output=True, text=True, timeout=120)
    assert run.returncode == 2 and "Traceback" not in run.stderr
    assert f"{broken}:2:21: error: objects[0].kind" in run.stderr
