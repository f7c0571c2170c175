"""File bundles: what a spec names (a task file with its skill folders, data sets and includes) packed, unpacked
elsewhere and found again there; outcomes name the original paths."""

from __future__ import annotations

import os
from pathlib import Path

from skilldsl.api import load_task
from skilldsl.evaluation.bundle import FileBundle, unpack

ROOT = Path(__file__).resolve().parents[2]


def test_a_task_travels_with_its_skill_folders_and_data_sets(tmp_path):
    task = os.path.relpath(ROOT / "tasks" / "peg_ring.task")
    spec = {"task": task, "options": {"label": "peg_ring", "n": 3}}
    bundle = FileBundle.of_specs([spec])
    folder = unpack(bundle.data, bundle.digest, cache=tmp_path)
    local = bundle.localise(spec, folder)
    assert local["options"] == spec["options"] and Path(local["task"]).is_relative_to(folder)
    moved = load_task(local["task"])
    original = load_task(task)
    assert moved == original                           # the same declarations, read from the copy
    for skill in moved.skills:                         # the skill folders resolve inside the copy
        assert Path(os.path.normpath(Path(local["task"]).parent / skill.path)).is_relative_to(folder)
        assert (Path(local["task"]).parent / skill.path / "skill.yaml").is_file()
    assert (Path(local["task"]).parent / "peg_ring_init.csv").read_bytes() == \
        (ROOT / "tasks" / "peg_ring_init.csv").read_bytes()
    outcome = {"task": local["task"], "error": f"cannot read {Path(local['task']).parent}/x.csv"}
    assert bundle.restore(outcome, folder) == {"task": task, "error": f"cannot read {ROOT / 'tasks'}/x.csv"}


def test_same_files_same_digest_and_unpacked_once(tmp_path):
    spec = {"task": str(ROOT / "tasks" / "pour_drink.task")}
    first, second = FileBundle.of_specs([spec]), FileBundle.of_specs([spec])
    assert first.digest == second.digest and first.data == second.data
    folder = unpack(first.data, first.digest, cache=tmp_path)
    assert unpack(b"not read again", first.digest, cache=tmp_path) == folder
    assert sorted(p.name for p in (tmp_path / first.digest).iterdir()) == ["skills", "tasks"]


def test_strings_that_name_no_file_or_skill_folder_stay_as_they_are():
    spec = {"task": None, "encoder": "gmr", "scene": {"name": "scenario1"}, "root": "/", "here": "."}
    bundle = FileBundle.of_specs([spec])
    assert bundle.digest == "" and bundle.localise(spec, Path("/nowhere")) == spec


def test_a_robot_file_travels_with_its_urdf_and_meshes(tmp_path):
    import re
    import shutil

    import pybullet_data

    from skilldsl.sim.description import ROBOTS_DIR, check_robot_file

    user = tmp_path / "user"
    shutil.copytree(Path(pybullet_data.getDataPath()) / "franka_panda", user / "franka_panda")
    (user / "myarm.yaml").write_text((ROBOTS_DIR / "panda.yaml").read_text().replace("name: panda", "name: myarm"))
    spec = {"task": str(ROOT / "tasks" / "pour_drink.task"), "options": {"arm": str(user / "myarm.yaml")}}
    bundle = FileBundle.of_specs([spec])
    named = set(re.findall(r'filename="([^"]+)"', (user / "franka_panda" / "panda.urdf").read_text()))
    unused = [p.relative_to(user) for p in (user / "franka_panda").glob("*.urdf") if p.name != "panda.urdf"]
    shutil.move(user, tmp_path / "gone")                 # the workers' machine has not the user's folder
    folder = unpack(bundle.data, bundle.digest, cache=tmp_path / "cache")
    arm = Path(bundle.localise(spec, folder)["options"]["arm"])
    assert arm.is_relative_to(folder) and arm.read_text().startswith("# yaml-language-server")
    copied = arm.parent / "franka_panda"
    assert (copied / "panda.urdf").is_file() and named
    assert all((copied / name.removeprefix("package://")).is_file() for name in named)
    assert not any((arm.parent / u).exists() for u in unused)      # what the URDF does not name stays home
    assert check_robot_file(arm).urdf == str(copied / "panda.urdf")   # loads from the copy, meshes and all
