"""``skilldsl check`` and ``skilldsl fmt``: outputs and exit codes."""

from __future__ import annotations

from pathlib import Path

import pytest

from skilldsl.cli import main
from skilldsl.lang.loader import parse_file

EXAMPLES = Path(__file__).parents[2] / "tasks" / "examples"


def test_check_valid_files(capsys):
    files = [str(EXAMPLES / "sequence.task"), str(EXAMPLES / "sequence.yaml")]
    assert main(["check", *files]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out == [f"{f}: ok" for f in files]


def test_check_invalid_file_exit_2_with_every_diagnostic(tmp_path, capsys):
    bad = tmp_path / "bad.task"
    bad.write_text("task t\ntree {\n  sequence memory {\n    look(drnk)\n    wiat(1)\n  }\n}\n")
    good = EXAMPLES / "conditions.task"
    assert main(["check", str(good), str(bad)]) == 2
    captured = capsys.readouterr()
    assert f"{good}: ok" in captured.out
    assert f"{bad}:5:5: error: syntax error: unexpected 'wiat'" in captured.err
    assert "hint: did you mean 'wait'?" in captured.err
    assert "Traceback" not in captured.err


def test_check_reports_all_errors(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("task: t\ntree:\n  sequence: memory\n  children:\n    - look: drnk\n    - wait: true\n")
    assert main(["check", str(bad)]) == 2
    err = capsys.readouterr().err
    assert f"{bad}:5:13: error: unknown parameter or marker 'drnk'" in err
    assert f"{bad}:6:13: error: the duration of wait must be a number, not a bool" in err
    assert err.rstrip().endswith("2 errors")


@pytest.mark.parametrize("source", sorted(EXAMPLES.glob("*.task")) + sorted(EXAMPLES.glob("*.yaml")),
                         ids=lambda p: p.name)
def test_fmt_round_trips(source, tmp_path, capsys):
    original = parse_file(source)
    for target in ("yaml", "task"):
        out = tmp_path / f"converted.{target}"
        assert main(["fmt", str(source), "--to", target, "-o", str(out)]) == 0
        assert parse_file(out) == original
        again = tmp_path / f"again.{target}"
        assert main(["fmt", str(out), "-o", str(again)]) == 0
        assert again.read_text() == out.read_text()  # formatting is idempotent


def test_fmt_to_stdout(capsys):
    assert main(["fmt", str(EXAMPLES / "sequence.yaml"), "--to", "task"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("# sequence.yaml: the same task") and "\ntask sequence_example\n" in out  # comments kept
    assert "skill reach(goal = pose(box).offset_world(0, 0, 0.1))" in out


def test_fmt_invalid_input_exit_2(tmp_path, capsys):
    bad = tmp_path / "bad.task"
    bad.write_text("task t\ntree { sequence memory {\n")
    assert main(["fmt", str(bad), "--to", "yaml"]) == 2
    assert f"{bad}:2:24: error: '{{' is never closed" in capsys.readouterr().err


def test_pour_drink_both_syntaxes_same_ast():
    tasks = Path(__file__).parents[2] / "tasks"
    for name in ("pour_drink", "pour_drink_robust"):
        assert parse_file(tasks / f"{name}.task") == parse_file(tasks / f"{name}.yaml")
