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
