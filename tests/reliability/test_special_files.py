"""Every file skilldsl reads must be a regular file, bounded by what is read: a link to /dev/zero, a FIFO or a
socket in the place of any input (task, include, skill.yaml, demonstration, model, scene, robot file, the URDFs
and meshes they name, a policy's data, a trace, a recording) is a located error, exit 2, at once."""

from __future__ import annotations

import os
import shutil
import socket
import tempfile
from pathlib import Path

import pybullet_data
import pytest
from hostile_helpers import bounded, cli, example_copy

from skilldsl.errors import UserError
from skilldsl.files import inputs
from skilldsl.files.inputs import NotARegularFile, read_regular_file
from skilldsl.nodes.bls import load_policy_data

PANDA = Path(pybullet_data.getDataPath()) / "franka_panda"
ROBOT_FILE = Path(__file__).resolve().parents[2] / "skilldsl" / "robots" / "panda.yaml"
KINDS = {"zero": "is a character device, not a regular file", "fifo": "is a FIFO (named pipe), not a regular file",
         "socket": "is a socket, not a regular file"}
KINEMATIC = ("run", "sequence.task", "--robot", "kinematic", "--scene", "scene.yaml")
OBJECTS = ("run", "sequence.task", "--robot", "kinematic", "--scene", "objects.yaml")


def make_special(path: Path, kind: str) -> None:
    """Put a link to /dev/zero, a FIFO or a socket at ``path`` (replacing what is there)."""
    if path.is_symlink() or path.exists():
        path.unlink()
    if kind == "zero":
        path.symlink_to("/dev/zero")
    elif kind == "fifo":
        os.mkfifo(path)
    else:   # a socket's path is at most 107 bytes: bind it in a short folder, then move it into place
        with tempfile.TemporaryDirectory(dir="/tmp") as short:
            with socket.socket(socket.AF_UNIX) as server:
                server.bind(f"{short}/s")
            os.rename(f"{short}/s", path)


def _robot_folder(folder: Path) -> None:
    """robot.yaml (the Panda's) beside arm.urdf (its URDF) and meshes/ (links to its meshes)."""
    (folder / "robot.yaml").write_text(ROBOT_FILE.read_text().replace("urdf: franka_panda/panda.urdf",
                                                                      "urdf: arm.urdf"))
    shutil.copy(PANDA / "panda.urdf", folder / "arm.urdf")
    for mesh in (PANDA / "meshes").rglob("*.obj"):
        link = folder / "meshes" / mesh.relative_to(PANDA / "meshes")
        link.parent.mkdir(parents=True, exist_ok=True)
        link.symlink_to(mesh)


SETUPS = {
    "include": lambda f: (f / "main.task").write_text('task main\ninclude "inc.task"\ntree { wait(1 s) }\n'),
    "scene mesh": lambda f: (f / "objects.yaml").write_text(
        "objects:\n- {name: thing, kind: mesh, file: thing.obj, xy: [0.45, 0.1], mass: 0}\n"),
    "scene mesh material": lambda f: ((f / "objects.yaml").write_text(
        "objects:\n- {name: thing, kind: mesh, file: thing.obj, xy: [0.45, 0.1], mass: 0}\n"),
        (f / "thing.obj").write_text("mtllib thing.mtl\nv 0 0 0\nv 0.01 0 0\nv 0 0.01 0\nf 1 2 3\n")),
    "scene urdf": lambda f: (f / "objects.yaml").write_text(
        "objects:\n- {name: crate, kind: urdf, file: crate.urdf, xy: [0.3, -0.1], mass: 0}\n"),
    "robot": _robot_folder,
    "policy": lambda f: (f / "policy.task").write_text(
        'task p\npolicy offsets { inputs: [force()], outputs: [dx], data: "data.csv" }\n'
        "tree { predict offsets }\n"),
    "trace": lambda f: None,
    "recording": lambda f: (f / "rec").mkdir(),
}
#: (file replaced, setup, command line, what the message says before the kind)
CASES = {
    "task file": ("special.task", None, ("check", "special.task"), "special.task:1:1: error: task file"),
    "include": ("inc.task", "include", ("check", "main.task"), "main.task:2:9: error: included file inc.task"),
    "skill.yaml": ("skills/reach/skill.yaml", None, ("check", "sequence.task"),
                   "sequence.task:7:7: error: skill 'reach': skills/reach/skill.yaml: skill file"),
    "demonstration": ("skills/reach/demos/demo_01.csv", None, ("train", "skills/reach", "--encoder", "dmp"),
                      "demo_01.csv: error: demonstration file"),
    "model": ("skills/reach/models/dmp.npz", None, (*KINEMATIC, "--no-train"),
              "dmp.npz: error: model is damaged (model file"),
    "scene file": ("scene.yaml", None, KINEMATIC, "scene.yaml: error: scene file"),
    "scene beside the task": ("scenes/default.yaml", None, ("run", "sequence.task", "--robot", "kinematic"),
                              "default.yaml: error: scene file"),
    "mesh of a scene": ("thing.obj", "scene mesh", OBJECTS, "objects.yaml:2:35: error: objects[0].file: file"),
    "material of a mesh": ("thing.mtl", "scene mesh material", OBJECTS,
                           "objects.yaml:2:35: error: objects[0].file: file"),
    "URDF of a scene": ("crate.urdf", "scene urdf", OBJECTS, "objects.yaml:2:35: error: objects[0].file: file"),
    "robot file": ("robot.yaml", "robot", ("run", "sequence.task", "--arm", "robot.yaml"),
                   "robot.yaml: error: robot file"),
    "URDF of a robot file": ("arm.urdf", "robot", ("run", "sequence.task", "--arm", "robot.yaml"),
                             "robot.yaml:5:7: error: urdf: file "),
    "mesh of a URDF": ("meshes/collision/link0.obj", "robot", ("run", "sequence.task", "--arm", "robot.yaml"),
                       "robot.yaml:5:7: error: urdf: file "),
    "policy data": ("data.csv", "policy", ("check", "policy.task"), "data file 'data.csv' of policy 'offsets'"),
    "trace (view)": ("run.jsonl", "trace", ("view", "run.jsonl", "-o", "page.html"), "run.jsonl: error: trace"),
    "trace (show --status)": ("run.jsonl", "trace", ("show", "sequence.task", "--status", "run.jsonl"),
                              "run.jsonl: error: trace"),
    "recording manifest": ("rec/recording.json", "recording", ("view", "rec"),
                           "recording.json: error: the recording's manifest"),
}


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("case", CASES.values(), ids=CASES.keys())
def test_a_special_file_in_the_place_of_an_input_is_a_located_error_at_once(tmp_path, monkeypatch, capsys, case,
                                                                            kind):
    name, setup, argv, said = case
    folder = example_copy(tmp_path)
    monkeypatch.chdir(folder)
    if setup is not None:
        SETUPS[setup](folder)
    make_special(folder / name, kind)
    with bounded(30, 256):
        outcome = cli(capsys, *argv)
    assert outcome.code == 2, outcome.err
    assert said in outcome.err
    if name == "data.csv":   # check sees it is not a regular file, without reading it
        assert "is not a regular file" in outcome.err
    elif kind == "zero" and "resolves to /dev/zero" in outcome.err:   # an include outside the task's folder
        assert name == "inc.task"
    else:
        assert KINDS[kind] in outcome.err


@pytest.mark.parametrize("kind", KINDS)
def test_the_reader_refuses_each_kind_naming_it(tmp_path, kind):
    make_special(tmp_path / "x", kind)
    with bounded(10, 64), pytest.raises(NotARegularFile) as refused:
        read_regular_file(tmp_path / "x", 1000)
    assert str(refused.value) == f"{tmp_path / 'x'} {KINDS[kind]}"
    with bounded(10, 64), pytest.raises(UserError, match=f"policy data file {KINDS[kind].split(' (')[0]}"):
        load_policy_data(tmp_path / "x", ["dx"])


def test_the_size_is_bounded_by_what_is_read_not_by_what_stat_says(tmp_path):
    status = Path("/proc/self/status")   # a regular file whose stat size is 0, with a kilobyte or so to read
    assert status.stat().st_size == 0
    assert len(read_regular_file(status, 100_000)) > 100
    with pytest.raises(NotARegularFile, match="is larger than 100 bytes"):
        read_regular_file(status, 100)
    exact = tmp_path / "exact"
    exact.write_bytes(b"x" * 100)
    assert read_regular_file(exact, 100) == b"x" * 100
    with pytest.raises(NotARegularFile, match="is larger than 99 bytes"):
        read_regular_file(exact, 99)


def test_a_fifo_put_in_place_after_the_check_is_refused_without_blocking(tmp_path, monkeypatch):
    os.mkfifo(tmp_path / "swapped")
    regular = os.stat(__file__)
    monkeypatch.setattr(inputs.os, "stat", lambda path: regular)   # what a check just before the swap saw
    with bounded(10, 64), pytest.raises(NotARegularFile, match="is a FIFO"):
        read_regular_file(tmp_path / "swapped", 1000)


def test_a_mesh_s_material_and_texture_are_checked_and_names_are_followed_one_level(tmp_path):
    from skilldsl.files.urdf import check_mesh

    (tmp_path / "m.obj").write_text("mtllib a.mtl\nv 0 0 0\n")
    (tmp_path / "a.mtl").write_text("newmtl x\nmap_Kd b.mtl\n")
    (tmp_path / "b.mtl").write_text("newmtl y\nmap_Kd a.mtl\n")   # a loop of names: not followed
    check_mesh(tmp_path / "m.obj")
    (tmp_path / "a.mtl").write_text("newmtl x\nmap_Kd skin.png\n")
    make_special(tmp_path / "skin.png", "fifo")
    with bounded(10, 64), pytest.raises(NotARegularFile, match="skin.png is a FIFO"):
        check_mesh(tmp_path / "m.obj")


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("name", ["camera.yaml", "images/0001.png"])
def test_a_special_camera_file_or_image_is_a_located_error_at_once(tmp_path, capsys, kind, name):
    from skilldsl.cameras.model import CameraModel, write_camera

    write_camera(CameraModel(640, 480, 600, 600, 320, 240, name="test"), tmp_path / "camera.yaml")
    (tmp_path / "images").mkdir()
    make_special(tmp_path / name, kind)
    with bounded(30, 256):
        outcome = cli(capsys, "perceive", tmp_path / "images", "--camera", tmp_path / "camera.yaml")
    assert outcome.code == 2 and f"{name.split('/')[-1]}: error: " in outcome.err and KINDS[kind] in outcome.err


def test_a_video_swapped_for_a_fifo_is_refused_without_blocking(tmp_path, monkeypatch):
    from skilldsl.cameras.model import CameraModel
    from skilldsl.cameras.sources import VideoFile

    make_special(tmp_path / "run.mp4", "fifo")
    with bounded(10, 64), pytest.raises(UserError, match="run.mp4: error: video file is a FIFO"):
        VideoFile(tmp_path / "run.mp4", CameraModel(640, 480, 600, 600, 320, 240))
