"""``skilldsl eval``: argument errors exit 2; a tiny generalisation campaign writes its tables, JSON and PNGs."""

from __future__ import annotations

import json

import pytest
from test_episode import PROBE, REACH

from skilldsl.cli import main


@pytest.fixture
def probe(tmp_path):
    path = tmp_path / "probe.task"
    path.write_text(PROBE.format(reach=REACH))
    return path


@pytest.mark.parametrize("extra, message", [
    (["--encoders", "dmp,nope"], "unknown encoder(s) nope"),
    (["--campaign", "nope"], "unknown campaign 'nope'"),
    (["--campaign", "task"], "does not fit this target"),   # the probe has no pick/place/pour
])
def test_bad_arguments_exit_2(probe, tmp_path, capsys, extra, message):
    code = main(["eval", str(probe), "--out", str(tmp_path / "out"), "--trials", "0", *extra])
    err = capsys.readouterr().err
    assert code == 2 and message in err


def test_missing_target_exits_2(tmp_path, capsys):
    assert main(["eval", str(tmp_path / "missing.task")]) == 2
    assert "no such task file or skill folder" in capsys.readouterr().err


def test_a_tiny_campaign_end_to_end(probe, tmp_path, capsys):
    out = tmp_path / "out"
    code = main(["eval", str(probe), "--encoders", "dmp", "--trials", "1", "--out", str(out), "--json",
                 "--no-progress"])
    captured = capsys.readouterr()
    assert code == 0, captured.err
    summary = json.loads(captured.out)
    assert list(summary) == ["generalisation"]
    cell = summary["generalisation"]["cells"]["reach"]["dmp"]
    assert (cell["success"], cell["valid"], cell["errors"]) == (1, 1, 0)
    saved = json.loads((out / "generalisation.json").read_text())
    [outcome] = json.loads((out / "generalisation.outcomes.json").read_text())["outcomes"]
    assert outcome["status"] == "ok" and outcome["runs"][0]["skill"] == "reach"
    assert saved["rates"] == [{"cell": "reach/dmp", "successes": 1, "trials": 1, "rate": 1.0,
                               "interval": [0.2065, 1.0]}]        # Wilson's 95% interval of 1 in 1
    assert "| REACH | 1/1 (100%, 20-100%) |" in (out / "generalisation.md").read_text()
    assert (out / "generalisation_trajectories.png").stat().st_size > 1000
    # the report says how to regenerate it, with every setting explicit, and from which commit
    report = (out / "generalisation.md").read_text()
    assert "skilldsl eval " in report and \
        "--encoders dmp --trials 1 --scenes 50 --disturbed 20 --seed 0 --split test" in report
    assert "the test split (scenes never used in development)" in report
    assert saved["provenance"]["command"] in report and saved["provenance"]["machine"]["cores"] >= 1
    assert saved["provenance"]["commit"] in report


def test_the_recorded_command_parses_back_to_the_same_settings(probe):
    import shlex

    from skilldsl.cli import build_parser
    from skilldsl.cli.eval import canonical_command
    from skilldsl.evaluation import Settings

    def settings(args):
        return Settings(tuple(args.encoders.split(",")), args.trials, args.scenes, args.seed, args.max_time,
                        args.disturbed, args.split)

    parser = build_parser()
    given = parser.parse_args(["eval", str(probe), "--encoders", "gmr,dmp", "--scenes", "3", "--max-time", "40",
                               "--split", "dev"])
    command = canonical_command(given, settings(given))
    again = parser.parse_args(shlex.split(shlex.join(command)))
    assert settings(again) == settings(given) and again.workers == given.workers
    assert again.campaign == given.campaign and again.target == given.target
