"""`skilldsl init DIR`: a project from the shipped skills and tasks, never over existing files."""

from __future__ import annotations

import json

from skilldsl.cli import main
from skilldsl.demos import load_demos
from skilldsl.shipped import SKILLS, TASKS


def test_init_writes_every_skill_with_its_demonstrations_and_every_task(tmp_path, capsys):
    assert main(["init", str(tmp_path / "demo"), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    project = tmp_path / "demo"
    for skill in (p.parent for p in SKILLS.glob("*/skill.yaml")):
        copied = project / "skills" / skill.name
        assert (copied / "skill.yaml").read_bytes() == (skill / "skill.yaml").read_bytes()
        assert len(load_demos(copied / "demos")) == len(list((skill / "demos").glob("*.csv"))) > 0
        assert not (copied / "models").exists()
    for task in TASKS.glob("*.task"):
        assert (project / "tasks" / task.name).read_text() == task.read_text()
    assert "README.md" in report["files"] and len(report["files"]) == len(list(project.rglob("*.*")))
    tasks = [str(project / "tasks" / name) for name in ("pour_drink.task", "pour_drink.yaml", "peg_ring.task")]
    assert main(["check", *tasks]) == 0


def test_init_refuses_a_folder_that_is_not_empty(tmp_path, capsys):
    (tmp_path / "notes.txt").write_text("mine")
    assert main(["init", str(tmp_path)]) == 2
    assert "not empty" in capsys.readouterr().err
    assert [p.name for p in tmp_path.iterdir()] == ["notes.txt"] and (tmp_path / "notes.txt").read_text() == "mine"


def test_init_into_an_empty_folder(tmp_path, capsys):
    assert main(["init", str(tmp_path)]) == 0
    assert f"into {tmp_path}" in capsys.readouterr().out
    assert (tmp_path / "tasks" / "pour_drink.task").is_file()
