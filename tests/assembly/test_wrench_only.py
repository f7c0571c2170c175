"""The paper's BLS input (the wrench alone) from the command line: ``skilldsl eval tasks/peg_ring.task --campaign
peg_ring_wrench_only``; and how a trial that fails counts its attempts."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np
from threadpoolctl import threadpool_limits

import skilldsl
from skilldsl.assembly import dataset
from skilldsl.assembly.experiment import run_peg_ring_trials, wrench_only_task
from skilldsl.cli import main
from skilldsl.evaluation import campaigns, load_builtin_campaigns
from skilldsl.evaluation.campaign import Settings, Target, campaigns_for
from skilldsl.lang import ast
from skilldsl.nodes.bls import load_policy_data, save_policy_data

ROOT = Path(__file__).resolve().parents[2]
TASK = ROOT / "tasks" / "peg_ring.task"


def test_the_wrench_only_campaign_is_offered_for_the_peg_ring_task_but_only_when_named():
    load_builtin_campaigns()
    campaign = campaigns()["peg_ring_wrench_only"]
    target = Target(str(TASK))
    assert campaign.applies(target) and not campaign.applies(Target(str(ROOT / "tasks" / "pour_drink.task")))
    assert [c.name for c in campaigns_for(target)] == ["peg_ring"]          # not part of --campaign all
    specs = campaign.build(target, Settings((), trials=7, seed=3, split="dev"))
    assert [(s["variant"], s["trials"], s["seed"]) for s in specs] == [("bls_wrench_only", 7, 3)]


def test_wrench_only_task_cuts_the_policy_inputs_to_the_wrench_and_collects_data_for_them(tmp_path, monkeypatch):
    seen = {}

    def collect(task, params, seed=0):
        seen["inputs"] = task.policy("ring").inputs
        return np.arange(12 * 6, dtype=float).reshape(12, 6), np.ones((12, 2))

    monkeypatch.setattr(dataset, "collect_initial_dataset", collect)
    task = skilldsl.load_task(TASK)
    variant = wrench_only_task(task, tmp_path / "init.csv")
    inputs = variant.policy("ring").inputs
    assert inputs == task.policy("ring").inputs[:2] == seen["inputs"]       # force(), torque() / 0.1
    X, _ = load_policy_data(tmp_path / "init.csv", ["dx", "dy"])
    assert X.shape == (12, 6)
    assert variant.policy("ring").data == str((tmp_path / "init.csv").resolve())


def test_eval_runs_the_wrench_only_campaign_and_writes_only_into_its_output(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    with threadpool_limits(1):
        code = main(["eval", str(TASK), "--campaign", "peg_ring_wrench_only", "--trials", "1", "--out", "out",
                     "--no-progress", "--json"])
    assert code == 0
    summary = json.loads(capsys.readouterr().out)["peg_ring_wrench_only"]
    assert set(summary) == {"bls_wrench_only", "paper"} and summary["bls_wrench_only"]["trials"] == 1
    assert [p.name for p in tmp_path.iterdir()] == ["out"]     # its initial data set went to a temporary folder
    report = json.loads((tmp_path / "out" / "peg_ring_wrench_only.json").read_text())
    assert "--campaign peg_ring_wrench_only" in report["provenance"]["command"]


def test_a_trial_that_uses_up_the_retry_limit_counts_one_attempt_per_prediction(tmp_path):
    # max_attempts = 2, and a BLS fitted to corrections of zero (the initial data set's inputs, zero labels):
    # every insertion is at the estimate, 4.3 mm from the ring (seed 2's first offset), where the peg cannot go
    # in (from <= 0.85 mm only). The task ends FAILURE after its second prediction: 2 predictions = 2 attempts
    task = skilldsl.load_task(TASK)
    outputs = list(task.policy("ring").outputs)
    X, Y = load_policy_data(ROOT / "tasks" / "peg_ring_init.csv", outputs)
    save_policy_data(tmp_path / "no_correction.csv", X, np.zeros_like(Y), outputs)
    params = tuple(dataclasses.replace(p, default=ast.Number(2)) if p.name == "max_attempts" else p
                   for p in task.params)
    policies = tuple(dataclasses.replace(p, data=str(tmp_path / "no_correction.csv")) for p in task.policies)
    short = dataclasses.replace(task, params=params, policies=policies)
    with threadpool_limits(1):
        [trial] = run_peg_ring_trials(trials=1, seed=2, task_path=short, progress=False, learning=False)
    assert trial.status == "FAILURE" and not trial.success
    assert trial.attempts == 2 and len(trial.points) == 3     # two predictions, three insertion points
