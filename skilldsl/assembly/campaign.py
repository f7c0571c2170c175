"""The ``peg_ring`` campaign of ``skilldsl eval``: the peg-in-ring assembly learning experiment (the
:mod:`skilldsl.assembly` plugin registers it).

Fits a task named ``peg_ring...`` (tasks/peg_ring.task, .yaml). ``--trials N`` is the number of insertions
(default 50 here, the paper's experiment uses 100), ``--seed`` draws the start offsets (``--split dev``: from
the base seed, as development did; ``test``: from :func:`~skilldsl.evaluation.splits.set_seed`), ``--max-time``
limits each trial of the tree. A learning run is one episode (the BLS learns across its trials): ``bls`` (the
paper's experiment), ``bls_frozen`` (the same BLS, never updated) and ``spiral`` (the blind baseline).
Everything else is :mod:`skilldsl.assembly.report`.

The ``peg_ring_wrench_only`` campaign runs only when named (``--campaign peg_ring_wrench_only``): the learning
run with the paper's own BLS input, the wrench alone, instead of the task's wrench and contact height; its
initial data set is collected for that input first (12 calibration insertions, as for the task's own).
"""

from __future__ import annotations

from pathlib import Path

from skilldsl.assembly.experiment import summarise as summarise_trials
from skilldsl.assembly.experiment import trial_folder
from skilldsl.assembly.report import (
    BLOCK,
    CAMPAIGNS,
    PAPER,
    across_seeds,
    learning_run,
    plot_attempts,
    plot_points,
    seeds_markdown,
)
from skilldsl.evaluation.campaign import Campaign, Settings, Target, task_named
from skilldsl.evaluation.rates import Rate
from skilldsl.evaluation.splits import set_seed

#: the variant of :func:`~skilldsl.assembly.report.learning_run` with the paper's BLS input
WRENCH_ONLY = "bls_wrench_only"


def build(target: Target, settings: Settings, variants=CAMPAIGNS) -> list[dict]:
    """One learning run per variant, all on the same start offsets."""
    seed = set_seed(settings.split, "peg_ring", settings.seed)
    return [{"variant": name, "task": target.task, "trials": settings.trials, "seed": seed,
             "base_seed": settings.seed, "max_time": settings.max_time} for name in variants]


def build_wrench_only(target: Target, settings: Settings) -> list[dict]:
    """The learning run with the paper's BLS input (the wrench alone), on the same start offsets."""
    return build(target, settings, variants=(WRENCH_ONLY,))


def episode(spec: dict) -> dict:
    """One learning run; with ``options["record"]`` (``eval --record-...``) every trial of the tree is recorded
    there and listed in the outcome's ``recordings`` (:mod:`skilldsl.replay.episodes`)."""
    folder = spec.get("options", {}).get("record")
    name, trials = learning_run(spec["variant"], spec["task"], spec["trials"], spec["seed"], record=folder,
                                max_time=spec.get("max_time"), arm=spec.get("options", {}).get("arm"))
    outcome = {"variant": name, "task": spec["task"], "seed": spec["seed"], "base_seed": spec.get("base_seed"),
               "trials": trials}
    if folder is not None:
        outcome["recordings"] = [_trial_recording(name, trial, folder) for trial in trials]
    return outcome


def _trial_recording(variant: str, trial: dict, folder: str) -> dict:
    reason = "" if trial["success"] else f"not inserted after {trial['attempts']} attempts ({trial['status']})"
    recorded = variant != "spiral"    # the blind baseline is scripted: no tree, no trace to replay
    return {"label": f"{variant} trial {trial['trial']}", "success": trial["success"], "reason": reason,
            "folder": str(trial_folder(folder, trial["trial"])) if recorded else None}


def _results(run: dict) -> list:
    from skilldsl.assembly.experiment import TrialResult

    return [TrialResult(**{k: v for k, v in r.items() if k != "insertions"}) for r in run["trials"]]


def _report(outcomes: list[dict]) -> dict:
    """The report of the figures: each variant's run of the first base seed."""
    runs = [o for o in outcomes if "variant" in o]
    report = {"task": runs[0]["task"] if runs else "", "trials": len(runs[0]["trials"]) if runs else 0,
              "seed": runs[0]["seed"] if runs else 0, "block": BLOCK, "paper": PAPER, "campaigns": {}}
    for run in runs:
        report["campaigns"].setdefault(run["variant"], {"summary": summarise_trials(_results(run)),
                                                        "trials": run["trials"]})
    return report


def summarise(outcomes: list[dict]) -> dict:
    """Per variant: each learning run's summary (one per base seed) and the figures across them."""
    runs: dict[str, list[dict]] = {}
    for run in (o for o in outcomes if "variant" in o):
        runs.setdefault(run["variant"], []).append(
            {"base_seed": run.get("base_seed"), "seed": run["seed"], **summarise_trials(_results(run))})
    return {name: {"runs": each, "across_seeds": across_seeds(each)} for name, each in runs.items()} | {"paper": PAPER}


def render(summary: dict) -> str:
    return seeds_markdown({name: s for name, s in summary.items() if name != "paper"}, BLOCK, PAPER)


def plot(outcomes: list[dict], summary: dict, folder) -> list:
    report = _report(outcomes)
    if not report["campaigns"]:
        return []
    folder = Path(folder)
    paths = [folder / "peg_ring_attempts.png", folder / "peg_ring_points.png"]
    plot_attempts(report, paths[0])
    plot_points(report, report["task"], paths[1])
    return paths


def rates(summary: dict) -> list[Rate]:
    """Each variant's trials that ended inserted, every base seed's pooled."""
    return [Rate(f"{name}/inserted", s["across_seeds"]["inserted"], s["across_seeds"]["trials"])
            for name, s in summary.items() if name != "paper" and s["across_seeds"]["trials"]]


CAMPAIGN = Campaign(
    "peg_ring", "peg-in-ring assembly (skill-transfer paper, experiment B): attempts per trial with a BLS "
    "learning online, the same BLS frozen, and a blind spiral search", build, episode, summarise, render, plot,
    task_named("peg_ring"), exclusive=True, rates=rates, across_seeds=True)

WRENCH_ONLY_CAMPAIGN = Campaign(
    "peg_ring_wrench_only", "peg-in-ring with the paper's BLS input, the wrench alone (the task's BLS also sees "
    "the contact height): attempts per trial while it learns", build_wrench_only, episode, summarise, render, plot,
    task_named("peg_ring"), exclusive=True, in_all=False, scenes=False, rates=rates, across_seeds=True)
