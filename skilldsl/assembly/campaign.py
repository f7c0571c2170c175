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
from skilldsl.assembly.report import BLOCK, CAMPAIGNS, PAPER, learning_run, markdown_table, plot_attempts, plot_points
from skilldsl.evaluation.campaign import Campaign, Settings, Target, task_named
from skilldsl.evaluation.rates import Rate
from skilldsl.evaluation.splits import set_seed

#: the variant of :func:`~skilldsl.assembly.report.learning_run` with the paper's BLS input
WRENCH_ONLY = "bls_wrench_only"


def build(target: Target, settings: Settings, variants=CAMPAIGNS) -> list[dict]:
    """One learning run per variant, all on the same start offsets."""
    seed = set_seed(settings.split, "peg_ring", settings.seed)
    return [{"variant": name, "task": target.task, "trials": settings.trials, "seed": seed,
             "max_time": settings.max_time} for name in variants]


def build_wrench_only(target: Target, settings: Settings) -> list[dict]:
    """The learning run with the paper's BLS input (the wrench alone), on the same start offsets."""
    return build(target, settings, variants=(WRENCH_ONLY,))


def episode(spec: dict) -> dict:
    """One learning run; with ``options["record"]`` (``eval --record-...``) every trial of the tree is recorded
    there and listed in the outcome's ``recordings`` (:mod:`skilldsl.replay.episodes`)."""
    folder = spec.get("options", {}).get("record")
    name, trials = learning_run(spec["variant"], spec["task"], spec["trials"], spec["seed"], record=folder,
                                max_time=spec.get("max_time"), arm=spec.get("options", {}).get("arm"))
    outcome = {"variant": name, "task": spec["task"], "seed": spec["seed"], "trials": trials}
    if folder is not None:
        outcome["recordings"] = [_trial_recording(name, trial, folder) for trial in trials]
    return outcome


def _trial_recording(variant: str, trial: dict, folder: str) -> dict:
    reason = "" if trial["success"] else f"not inserted after {trial['attempts']} attempts ({trial['status']})"
    recorded = variant != "spiral"    # the blind baseline is scripted: no tree, no trace to replay
    return {"label": f"{variant} trial {trial['trial']}", "success": trial["success"], "reason": reason,
            "folder": str(trial_folder(folder, trial["trial"])) if recorded else None}


def _report(outcomes: list[dict]) -> dict:
    from skilldsl.assembly.experiment import TrialResult

    runs = [o for o in outcomes if "variant" in o]
    report = {"task": runs[0]["task"] if runs else "", "trials": len(runs[0]["trials"]) if runs else 0,
              "seed": runs[0]["seed"] if runs else 0, "block": BLOCK, "paper": PAPER, "campaigns": {}}
    for run in runs:
        results = [TrialResult(**{k: v for k, v in r.items() if k != "insertions"}) for r in run["trials"]]
        report["campaigns"][run["variant"]] = {"summary": summarise_trials(results), "trials": run["trials"]}
    return report


def summarise(outcomes: list[dict]) -> dict:
    report = _report(outcomes)
    return {name: c["summary"] for name, c in report["campaigns"].items()} | {"paper": PAPER}


def render(summary: dict) -> str:
    campaigns = {name: {"summary": s} for name, s in summary.items() if name != "paper"}
    return "## Peg-in-ring: average attempts per block of trials\n\n" + markdown_table(
        {"campaigns": campaigns, "block": BLOCK, "paper": PAPER})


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
    """Each variant's trials that ended inserted."""
    return [Rate(f"{name}/inserted", round(s["success_rate"] * s["trials"]), s["trials"])
            for name, s in summary.items() if name != "paper" and s["trials"]]


CAMPAIGN = Campaign(
    "peg_ring", "peg-in-ring assembly (skill-transfer paper, experiment B): attempts per trial with a BLS "
    "learning online, the same BLS frozen, and a blind spiral search", build, episode, summarise, render, plot,
    task_named("peg_ring"), exclusive=True, rates=rates)

WRENCH_ONLY_CAMPAIGN = Campaign(
    "peg_ring_wrench_only", "peg-in-ring with the paper's BLS input, the wrench alone (the task's BLS also sees "
    "the contact height): attempts per trial while it learns", build_wrench_only, episode, summarise, render, plot,
    task_named("peg_ring"), exclusive=True, in_all=False, scenes=False, rates=rates)
