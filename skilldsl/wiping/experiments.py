"""Experiments 1-3 of the skill-transfer paper's table wiping, a randomised campaign, and the report.

* Experiment 1: sweep the parts along +x into the zone at the far end (three rows).
* Experiment 2: the same with two pushes of a person during wiping (the paper's two human disturbances).
* Experiment 3: start and end changed and the wiping direction turned by 90 deg (along +y), no new
  demonstrations (rdmp rotates the taught skills).
* Campaign: ``episodes`` episodes with random part layouts, random direction (+x or +y set-ups, with random
  shifts of start and end) and one or two random pushes (time, duration 1-2 s, 30-50 N, any horizontal
  direction).

Episodes run through :func:`skilldsl.evaluation.run_campaign` (parallel, results in a fixed order); the same
functions back the ``wiping`` campaign of ``skilldsl eval`` (:mod:`skilldsl.wiping.campaign`).
:func:`evaluate_wipe_table` runs them all, writes ``report.json``, ``report.md`` and the path figure
(:mod:`skilldsl.wiping.figure`) to ``out_dir`` and returns the report.
"""

from __future__ import annotations

import json
from dataclasses import asdict, replace
from pathlib import Path

import numpy as np

from skilldsl.files.outputs import write_atomic
from skilldsl.scenes.disturbances import Push, parse_disturbance
from skilldsl.wiping.episode import TASK, EpisodeSpec, run_episode

#: the goals of issue 6
SUCCESS_GOAL, FORCE_RMS_GOAL = 0.95, 0.20


def paper_experiments(seed: int = 0, force: float = 10.0) -> list[EpisodeSpec]:
    """Experiments 1-3 (see the module docstring)."""
    pushes = (Push(5.5, 1.5, (0.0, 40.0, 0.0)), Push(19.5, 1.5, (-20.0, -35.0, 0.0)))
    return [
        EpisodeSpec("experiment 1", seed=seed, force=force),
        EpisodeSpec("experiment 2", seed=seed, force=force, disturbances=pushes),
        EpisodeSpec("experiment 3", start=(0.48, -0.12), end=(0.48, 0.10), seed=seed, force=force),
    ]


def random_episodes(episodes: int, seed: int = 0, force: float = 10.0) -> list[EpisodeSpec]:
    """The randomised campaign (see the module docstring); deterministic per seed."""
    rng = np.random.default_rng([seed, 66])
    specs = []
    for k in range(episodes):
        if rng.random() < 0.5:
            x0, y0 = 0.32 + rng.uniform(-0.02, 0.02), -0.08 + rng.uniform(-0.03, 0.03)
            start, end = (x0, y0), (x0 + rng.uniform(0.18, 0.22), y0)
        else:
            x0, y0 = 0.48 + rng.uniform(-0.02, 0.02), -0.12 + rng.uniform(-0.03, 0.03)
            start, end = (x0, y0), (x0, y0 + rng.uniform(0.18, 0.22))
        pushes = []
        for _ in range(int(rng.integers(1, 3))):
            angle = rng.uniform(0, 2 * np.pi)
            size = rng.uniform(30.0, 50.0)
            pushes.append(Push(round(float(rng.uniform(4.0, 30.0)), 2), round(float(rng.uniform(1.0, 2.0)), 2),
                               (size * np.cos(angle), size * np.sin(angle), 0.0)))
        specs.append(EpisodeSpec(f"random {k}", start=start, end=end, seed=seed * 1000 + k, force=force,
                                 parts=int(rng.integers(10, 13)), disturbances=tuple(pushes)))
    return specs


# -- campaign plumbing (JSON-able specs and outcomes) -----------------------------------------------------------
def spec_options(spec: EpisodeSpec, keep_path: bool = False) -> dict:
    """``spec`` as JSON-able options (and whether the outcome keeps the path, for the figure). The pushes are
    written without their kind (a disturbance without one is a push), as the campaign's specs always were: the
    same specs, the same resume digests."""
    options = asdict(spec)
    options["disturbances"] = [{k: v for k, v in d.to_dict().items() if k != "kind"} for d in spec.disturbances]
    options["keep_path"] = keep_path
    return options


def spec_from_options(options: dict) -> tuple[EpisodeSpec, bool]:
    options = dict(options)
    options.pop("record", None)   # where ``skilldsl eval --record-...`` records the episode: see episode()
    keep_path = bool(options.pop("keep_path", False))
    options["disturbances"] = tuple(parse_disturbance(d) for d in options.get("disturbances", ()))
    options["start"], options["end"] = tuple(options["start"]), tuple(options["end"])
    return EpisodeSpec(**options), keep_path


def episode(spec: dict) -> dict:
    """One campaign episode (:func:`skilldsl.evaluation.run_campaign` calls it in a worker), recorded into
    ``options["record"]`` when the spec has one."""
    episode_spec, keep_path = spec_from_options(spec["options"])
    folder = spec["options"].get("record")
    recorder = None
    if folder is not None:
        from skilldsl.replay import RunRecorder

        recorder = RunRecorder(folder)
    try:
        result = run_episode(episode_spec, spec.get("task") or TASK, recorder=recorder)
    finally:
        if recorder is not None:
            recorder.close()
    outcome = json.loads(json.dumps(result.summary(), default=float))
    outcome["task_status"] = outcome.pop("status")    # "status" is the campaign runner's ("ok" / "error")
    if keep_path:
        outcome["path"] = np.round(result.path, 5).tolist()
        outcome["segments"] = [list(s) for s in result.segments]
    return outcome


def build_specs(task: str | Path, episodes: int, seed: int = 0, force: float = 10.0,
                max_time: float | None = None, split: str = "dev") -> list:
    """Campaign specs: experiments 1-3 on ``seed`` (keeping their paths for the figure), then the random
    episodes of ``split`` (:func:`~skilldsl.evaluation.splits.set_seed`: dev draws them from ``seed``);
    ``max_time`` [s] replaces each episode's robot-time limit."""
    from skilldsl.evaluation import EpisodeSpec as CampaignSpec
    from skilldsl.evaluation.splits import set_seed

    random = random_episodes(episodes, set_seed(split, "wiping", seed), force)
    specs = [(s, True) for s in paper_experiments(seed, force)] + [(s, False) for s in random]
    if max_time is not None:
        specs = [(replace(s, max_time=float(max_time)), keep) for s, keep in specs]
    return [CampaignSpec("wiping", task=str(task), seed=s.seed, options=spec_options(s, keep))
            for s, keep in specs]


def _failed(outcome: dict) -> dict:
    return {"name": outcome["spec"]["options"]["name"], "success": False, "task_status": "error",
            "reason": outcome.get("error"), "parts": outcome["spec"]["options"]["parts"], "parts_in_zone": 0,
            "force_rms_error": float("nan"), "force_max_error": float("nan"), "disturbances": [],
            "pushed_during": [], "recoveries": 0, "off_track": 0, "skill_runs": {}, "duration": 0.0}


def summarise(outcomes: list[dict]) -> dict:
    """The report of a campaign's outcomes (experiments first, as built by :func:`build_specs`)."""
    rows = [o if o.get("status") == "ok" else _failed(o) for o in outcomes]
    rows = [{k: v for k, v in r.items() if k not in ("path", "segments", "spec", "index", "wall_time", "status",
                                                     "error")} for r in rows]
    experiments = [r for r in rows if r["name"].startswith("experiment")]
    campaign = [r for r in rows if not r["name"].startswith("experiment")]
    force = float(outcomes[0]["spec"]["options"]["force"]) if outcomes else 10.0
    rms = np.array([r["force_rms_error"] for r in campaign], dtype=float)
    summary = {
        "force_setpoint": force,
        "experiments": experiments,
        "campaign": {
            "episodes": len(campaign),
            "success_rate": float(np.mean([r["success"] for r in campaign])) if campaign else float("nan"),
            "parts_in_zone": int(sum(r["parts_in_zone"] for r in campaign)),
            "parts": int(sum(r["parts"] for r in campaign)),
            "force_rms_error_mean": float(np.nanmean(rms)) if rms.size else float("nan"),
            "force_rms_error_worst": float(np.nanmax(rms)) if rms.size else float("nan"),
            "force_max_error_worst": float(np.nanmax([r["force_max_error"] for r in campaign]))
            if campaign else float("nan"),
            "disturbances": int(sum(len(r["disturbances"]) for r in campaign)),
            "disturbances_during_wiping": int(sum(r["pushed_during"].count("wipe") for r in campaign)),
            "recoveries": int(sum(r["recoveries"] for r in campaign)),
            "episodes_detail": campaign,
        },
    }
    c = summary["campaign"]
    summary["goals"] = {
        "experiments_succeed": bool(experiments) and all(r["success"] for r in experiments),
        "campaign_success_rate_at_least_95%": bool(c["success_rate"] >= SUCCESS_GOAL),
        "force_rms_within_20%": bool(rows) and all(r["force_rms_error"] <= FORCE_RMS_GOAL * force for r in rows),
    }
    return summary


def render(summary: dict) -> str:
    """Markdown: the goals, then one row per episode."""
    force = summary["force_setpoint"]
    c = summary["campaign"]
    lines = [f"Contact force set-point {force:g} N. Random episodes: {c['episodes']}, success rate "
             f"{100 * c['success_rate']:.1f}%, parts in zone {c['parts_in_zone']}/{c['parts']}, force RMS error "
             f"mean {c['force_rms_error_mean']:.2f} N, worst {c['force_rms_error_worst']:.2f} N; "
             f"{c['disturbances']} pushes ({c['disturbances_during_wiping']} during wiping), "
             f"{c['recoveries']} recoveries.", "",
             "Goals: " + ", ".join(f"{k}: {'met' if v else 'NOT met'}" for k, v in summary["goals"].items()), "",
             "| episode | success | parts in zone | force RMS error N (% of set) | max error N | pushes (during) | "
             "off track | recoveries | duration s |", "|---|---|---|---|---|---|---|---|---|"]
    for r in [*summary["experiments"], *c["episodes_detail"]]:
        during = ", ".join(r["pushed_during"]) or "-"
        lines.append(f"| {r['name']} | {'yes' if r['success'] else 'no'} | {r['parts_in_zone']}/{r['parts']} | "
                     f"{r['force_rms_error']:.2f} ({100 * r['force_rms_error'] / force:.1f}%) | "
                     f"{r['force_max_error']:.2f} | {len(r['disturbances'])} ({during}) | {r['off_track']} | "
                     f"{r['recoveries']} | {r['duration']:.1f} |")
    return "\n".join(lines) + "\n"


def plot(outcomes: list[dict], summary: dict, folder: str | Path) -> list[Path]:
    """The path figure of the episodes that kept their path (experiments 1-3)."""
    from skilldsl.wiping.figure import PathRecord, plot_paths

    records = [PathRecord(o["name"], o["success"], o["parts_in_zone"], o["parts"], np.asarray(o["path"]),
                          [tuple(s) for s in o["segments"]], [tuple(d) for d in o["disturbances"]])
               for o in outcomes if o.get("status") == "ok" and "path" in o]
    return [plot_paths(records, Path(folder) / "wipe_paths.png")] if records else []


def evaluate_wipe_table(task_path: str | Path = TASK, episodes: int = 20, seed: int = 0, workers: int = 1,
                        out_dir: str | Path = "out/wipe_table", force: float = 10.0,
                        progress: bool | None = None, split: str = "dev") -> dict:
    """Run experiments 1-3 and ``episodes`` random episodes of ``split`` (``dev``: drawn from ``seed``, as
    development did; ``test``: as ``skilldsl eval --split test`` draws them); write and return the report."""
    from skilldsl.evaluation import run_campaign

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    specs = build_specs(task_path, episodes, seed, force, split=split)
    outcomes = run_campaign(specs, episode, workers=workers, progress=progress, description="wipe_table")
    report = {"task": str(task_path), "seed": seed, **summarise(outcomes)}
    figures = plot(outcomes, report, out)
    report["figure"] = str(figures[0]) if figures else None
    write_atomic(out / "report.json", json.dumps(report, indent=2, default=float))
    write_atomic(out / "report.md", render(report))
    return report
