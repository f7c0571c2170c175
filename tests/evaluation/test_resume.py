"""Resumable campaigns: outcomes appended as episodes finish, an interrupted campaign resumed equals an
uninterrupted one, another campaign's results are refused, and ``skilldsl eval`` survives SIGTERM."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import fake_campaign
import fake_episodes
import pytest

from skilldsl.cli import main
from skilldsl.evaluation import EpisodeSpec, run_campaign
from skilldsl.evaluation.episode_log import CampaignMismatch, EpisodeLog

HERE = Path(__file__).resolve().parent


def _specs(tmp_path, n=6, stop_at=3) -> list[EpisodeSpec]:
    options = {"stop_at": stop_at, "marker": str(tmp_path / "stopped"), "calls": str(tmp_path / "calls")}
    return [EpisodeSpec("fake", encoder="enc", seed=i, options=options) for i in range(n)]


def _strip(outcomes: list[dict]) -> list[dict]:
    return [{k: v for k, v in o.items() if k != "wall_time"} for o in outcomes]


def _calls(tmp_path) -> list[int]:
    return [int(line) for line in (tmp_path / "calls").read_text().split()]


def test_an_interrupted_campaign_resumes_where_it_stopped_and_equals_an_uninterrupted_one(tmp_path):
    results = tmp_path / "out" / "fake.episodes.jsonl"
    specs = _specs(tmp_path)
    with pytest.raises(KeyboardInterrupt):
        run_campaign(specs, fake_episodes.interrupted_once, progress=False, results=results)
    lines = results.read_text().splitlines()
    assert len(lines) == 1 + 3                                 # the header and the three finished episodes
    resumed = run_campaign(specs, fake_episodes.interrupted_once, progress=False, results=results)
    assert _calls(tmp_path) == [0, 1, 2, 3, 3, 4, 5]           # only the unfinished episodes ran again
    (tmp_path / "calls").unlink()
    uninterrupted = run_campaign(specs, fake_episodes.interrupted_once, progress=False)
    assert _strip(resumed) == _strip(json.loads(json.dumps(uninterrupted)))
    again = run_campaign(specs, fake_episodes.interrupted_once, progress=False, results=results)
    assert again == resumed and _calls(tmp_path) == list(range(6))   # nothing left to run
    fresh = run_campaign(specs, fake_episodes.interrupted_once, progress=False, results=results, fresh=True)
    assert _strip(fresh) == _strip(resumed) and _calls(tmp_path) == list(range(6)) * 2


def test_a_line_cut_short_is_dropped_and_its_episode_runs_again(tmp_path):
    results = tmp_path / "fake.episodes.jsonl"
    specs = _specs(tmp_path, n=3, stop_at=-1)
    complete = run_campaign(specs, fake_episodes.interrupted_once, progress=False, results=results)
    text = results.read_text()
    results.write_text(text[: len(text) - 20])                 # the machine was lost while writing the last one
    resumed = run_campaign(specs, fake_episodes.interrupted_once, progress=False, results=results)
    assert _strip(resumed) == _strip(complete)
    assert _calls(tmp_path) == [0, 1, 2, 2]
    assert len(results.read_text().splitlines()) == 4 and results.read_text().endswith("\n")


def test_results_of_another_campaign_are_refused(tmp_path):
    results = tmp_path / "fake.episodes.jsonl"
    run_campaign(_specs(tmp_path, n=2, stop_at=-1), fake_episodes.interrupted_once, progress=False, results=results)
    with pytest.raises(CampaignMismatch, match="another campaign.*--fresh"):
        EpisodeLog(results, "fake_episodes.interrupted_once", [s.to_dict() for s in _specs(tmp_path, n=3)])
    results.write_text("not json at all\n")
    with pytest.raises(CampaignMismatch, match="not a skilldsl results file"):
        EpisodeLog(results, "x", [])


def _eval(out: Path, task: Path, workers: int = 1) -> list[str]:
    return ["eval", str(task), "--trials", "8", "--workers", str(workers), "--out", str(out), "--json",
            "--no-progress"]


def test_eval_stopped_by_sigterm_resumes_to_the_same_report(tmp_path, capsys):
    task = tmp_path / "fake_campaign.task"
    task.write_text(fake_campaign.TASK)
    assert main(_eval(tmp_path / "whole", task)) == 0
    uninterrupted = json.loads(capsys.readouterr().out)
    out = tmp_path / "stopped"
    command = [sys.executable, "-c", f"import sys; sys.path.insert(0, {str(HERE)!r}); import fake_campaign; "
               "sys.exit(fake_campaign.main(sys.argv[1:]))", *_eval(out, task, workers=2)]
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    results = out / "fake.episodes.jsonl"
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and process.poll() is None and \
            (not results.is_file() or len(results.read_text().splitlines()) < 3):
        time.sleep(0.05)
    process.send_signal(signal.SIGTERM)
    _, err = process.communicate(timeout=60)
    assert process.returncode == 128 + signal.SIGTERM, err
    assert "run the same command again to resume" in err and "Traceback" not in err
    finished = len(results.read_text().splitlines()) - 1
    assert 2 <= finished < 8 and not (out / "fake.json").exists()
    assert main(_eval(out, task)) == 0
    assert json.loads(capsys.readouterr().out) == uninterrupted
    saved = json.loads((out / "fake.outcomes.json").read_text())["outcomes"]
    whole = json.loads((tmp_path / "whole" / "fake.outcomes.json").read_text())["outcomes"]
    assert _strip(saved) == _strip(whole)
