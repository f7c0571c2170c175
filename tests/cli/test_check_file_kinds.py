"""`skilldsl check` knows every kind of file: task, scene, robot and skill files are each recognised and checked
against their own format, with located errors; a new kind is one registration."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from skilldsl.cli import main
from skilldsl.cli.file_kinds import FILE_KINDS, FileKind, kind_of, register_file_kind
from skilldsl.errors import UserError

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = {"scene": sorted((ROOT / "tasks" / "scenes").glob("*.yaml")),
           "robot": sorted((ROOT / "skilldsl" / "robots").glob("*.yaml")),
           "skill": sorted((ROOT / "skills").glob("*/skill.yaml")),
           "task": sorted((ROOT / "tasks").glob("*.task")) + sorted((ROOT / "tasks").glob("*.yaml"))}


@pytest.mark.parametrize("kind", SHIPPED)
def test_every_shipped_file_is_recognised_as_its_kind(kind):
    assert SHIPPED[kind] and {kind_of(path).name for path in SHIPPED[kind]} == {kind}


def test_check_passes_the_shipped_scene_robot_and_skill_files(capsys):
    files = [str(p) for kind in ("scene", "robot", "skill") for p in SHIPPED[kind]]
    assert main(["check", *files]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0] == f"{ROOT / 'tasks' / 'scenes' / 'peg_ring.yaml'}: ok (scene file)"
    assert len(out) == len(files) and all(": ok (" in line for line in out)


def _check(tmp_path, name: str, text: str, capsys, *options) -> tuple[int, str]:
    path = tmp_path / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    code = main(["check", *options, str(path)])
    captured = capsys.readouterr()
    return code, captured.err + captured.out


def test_a_scene_error_is_located(tmp_path, capsys):
    code, out = _check(tmp_path, "s.yaml", "objects:\n  - {name: cup, kind: mug, xy: [0.3, 0]}\n", capsys)
    assert code == 2 and "s.yaml:2:23: error: objects[0].kind: 'mug' is not one of" in out


def test_a_misspelt_scene_key_is_named_at_its_line(tmp_path, capsys):
    code, out = _check(tmp_path, "s.yaml", "name: s\nobjets: []\n", capsys)
    assert code == 2 and "s.yaml:2:1: error: objets: unknown scene key" in out


def test_a_robot_file_error_is_located(tmp_path, capsys):
    text = (ROOT / "skilldsl" / "robots" / "xarm6.yaml").read_text().replace("name: xarm6", "name: 6")
    code, out = _check(tmp_path, "arm.yaml", text, capsys)
    assert code == 2 and "arm.yaml:3:7: error: name: 6 is not of type 'string'" in out, out


def test_a_skill_file_error_is_located(tmp_path, capsys):
    code, out = _check(tmp_path, "reach/skill.yaml", "name: reach\nencodr: dmp\n", capsys)
    assert code == 2 and "skill.yaml:2:1: error: unknown key 'encodr'" in out, out


def test_the_schema_line_decides_the_kind(tmp_path, capsys):
    code, out = _check(tmp_path, "r.yaml", "# yaml-language-server: $schema=../skilldsl/schema/robot.schema.json\n"
                                           "name: r\n", capsys)
    assert code == 2 and "r.yaml:2:1: error: 'urdf' is missing" in out, out


def test_a_file_of_no_known_kind_says_which_kinds_there_are(tmp_path, capsys):
    code, out = _check(tmp_path, "x.yaml", "colour: red\n", capsys)
    assert code == 2 and "x.yaml:1:1: error: not a kind of file skilldsl knows (task, skill, robot, scene)" in out
    code, out = _check(tmp_path, "y.yaml", "a: [\n", capsys)
    assert code == 2 and "y.yaml:2:1: error: not valid YAML" in out


def test_json_format_reports_any_kind(tmp_path, capsys):
    code, out = _check(tmp_path, "s.yaml", "settle_s: -1\n", capsys, "--format", "json")
    [record] = json.loads(out)
    assert code == 2 and (record["line"], record["column"]) == (1, 11) and "settle_s" in record["message"]


def test_a_new_kind_of_file_is_one_registration(tmp_path, capsys):
    def check(path: Path, trusted: bool) -> None:
        if "lesson" not in path.read_text():
            raise UserError("a teaching file names its lesson", str(path), 2, 1)

    kind = register_file_kind(FileKind("teaching", "teaching", lambda path, keys: False, check), before="scene")
    try:
        assert [k.name for k in FILE_KINDS].index("teaching") == [k.name for k in FILE_KINDS].index("scene") - 1
        modeline = "# yaml-language-server: $schema=teaching.schema.json\n"
        assert _check(tmp_path, "t.yaml", modeline + "lesson: 1\n", capsys)[1].endswith("ok (teaching file)\n")
        code, out = _check(tmp_path, "u.yaml", modeline + "name: x\n", capsys)
        assert code == 2 and "u.yaml:2:1: error: a teaching file names its lesson" in out
    finally:
        FILE_KINDS.remove(kind)
