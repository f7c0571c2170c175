"""Options of every command: --version, examples in --help, -v/-q through logging, colour, JSON output."""

from __future__ import annotations

import argparse
import io
import json
import logging
import re
from importlib.metadata import version
from pathlib import Path

import pytest

from skilldsl.cli import build_parser, console, main

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "tasks" / "examples"


def subcommand_parsers() -> dict[str, argparse.ArgumentParser]:
    parser = build_parser()
    (action,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    return dict(action.choices)


def test_version_is_the_installed_distributions(capsys):
    with pytest.raises(SystemExit) as exit:
        main(["--version"])
    assert exit.value.code == 0
    assert capsys.readouterr().out.strip() == f"skilldsl {version('skilldsl')}"


def test_every_subcommand_help_ends_with_examples_of_itself():
    parsers = subcommand_parsers()
    assert {"check", "run", "train", "demos", "fmt", "show", "reproduce", "eval"} <= set(parsers)
    for name, parser in parsers.items():
        commands = example_commands(parser)
        assert commands and all(c[0] == name for c in commands), name


def example_commands(parser: argparse.ArgumentParser) -> list[list[str]]:
    """The arguments after ``skilldsl`` of each example line of ``parser``'s help (up to a shell operator)."""
    examples = parser.format_help().split("examples:\n", 1)[1]
    commands = []
    for line in examples.splitlines():
        command = re.split(r"#|&&|>|\)|\|", line.partition("skilldsl ")[2])[0].split()
        if line.strip():
            commands.append(command)
    return commands


def test_the_examples_parse(capsys):
    for parser in subcommand_parsers().values():
        for command in example_commands(parser):
            build_parser().parse_args(command)  # raises UserError on a wrong example


def test_quiet_and_verbose_after_the_subcommand_set_the_log_level(skill_dir, capsys):
    assert main(["train", str(skill_dir), "--encoder", "dmp", "-v"]) == 0
    err = capsys.readouterr().err
    assert f"training dmp on {skill_dir}" in err
    assert main(["-v", "-q", "train", str(skill_dir), "--encoder", "dmp"]) == 0
    assert "training dmp" not in capsys.readouterr().err
    assert logging.getLogger("skilldsl").level == logging.INFO  # -v -q cancel out
    main(["check", "-qq", str(EXAMPLES / "sequence.task")])
    assert logging.getLogger("skilldsl").level == logging.ERROR


def test_warnings_are_prefixed_and_info_is_plain(capsys):
    logger = console.configure_logging(0)
    logging.getLogger("skilldsl.cli.run").info("skill pick: training dmp on first use")
    logger.warning("3 episodes crashed")
    logging.getLogger("skilldsl.cli.run").debug("hidden")
    assert capsys.readouterr().err == "skill pick: training dmp on first use\nskilldsl: warning: 3 episodes crashed\n"


class Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_colour_only_on_a_terminal_and_never_with_no_color(monkeypatch):
    monkeypatch.delenv("NO_COLOR", raising=False)
    monkeypatch.delenv("FORCE_COLOR", raising=False)
    monkeypatch.setenv("TERM", "xterm")
    line = "a.task:3:5: error: unknown marker 'drnk'"
    coloured = console.paint_diagnostics(line, Terminal())
    assert coloured != line and "\033[1;31merror\033[0m:" in coloured
    assert console.paint_status("SUCCESS", Terminal(), 8) == "\033[32mSUCCESS \033[0m"
    assert console.paint_diagnostics(line, io.StringIO()) == line  # not a terminal
    monkeypatch.setenv("NO_COLOR", "1")
    assert console.paint_diagnostics(line, Terminal()) == line
    monkeypatch.setenv("FORCE_COLOR", "1")
    assert console.paint("ok", "green", Terminal()) == "ok"  # NO_COLOR wins


def test_check_json_lists_every_diagnostic_with_its_range(tmp_path, capsys):
    bad = tmp_path / "bad.task"
    bad.write_text("task bad\nmarker drink = 1\ntree {\n  sequence memory {\n    look\n"
                   "    condition marker_visible(drnk)\n  }\n}\n")
    good = EXAMPLES / "sequence.task"
    assert main(["check", "--format", "json", str(good), str(bad)]) == 2
    records = json.loads(capsys.readouterr().out)
    assert [(r["path"], r["line"], r["column"], r["end_line"], r["end_column"], r["severity"]) for r in records] == [
        (str(bad), 6, 30, 6, 34, "error")]
    assert records[0]["message"] == "unknown parameter or marker 'drnk'"
    assert records[0]["hint"] == "did you mean 'drink'?"
    assert main(["check", "--format", "json", str(good)]) == 0
    assert json.loads(capsys.readouterr().out) == []


def test_check_json_of_a_missing_file(tmp_path, capsys):
    missing = tmp_path / "missing.task"
    assert main(["check", "--format", "json", str(missing)]) == 2
    (record,) = json.loads(capsys.readouterr().out)
    assert record["path"] == str(missing) and "not found" in record["message"]


def test_train_json_names_every_model_written(skill_dir, capsys):
    assert main(["train", str(skill_dir), "--encoder", "dmp", "--json"]) == 0
    (record,) = json.loads(capsys.readouterr().out)
    assert record == {"encoder": "dmp", "skill": "pick", "demonstrations": 3,
                      "model": str(skill_dir / "models" / "dmp.npz")}
    assert Path(record["model"]).is_file()
