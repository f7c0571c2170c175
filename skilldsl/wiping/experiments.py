"""Experiments 1-3 of the skill-transfer paper's table wiping, a randomised campaign, and the report.

* Experiment 1: sweep the parts along +x into the zone at the far end (three rows).
* Experiment 2: the same with two pushes of a person during wiping (the paper's two human disturbances).
* Experiment 3: start and end changed and the wiping direction turned by 90 deg (along +y), no new
  demonstrations (rdmp rotates the taught skills).
* Campaign: ``episodes`` episodes with random part layouts, random direction (+x or +y set-ups, with random
  shifts of start and end) and one or two random pushes (time, duration 1-2 s, 30-50 N, any horizontal
  direction).

:func:`evaluate_wipe_table` runs them all (in ``workers`` processes), writes ``report.json``, ``report.md``
and one path figure per experiment (:mod:`skilldsl.wiping.figure`) to ``out_dir`` and returns the report.
"""

from __future__ import annotations

import json
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from skilldsl.wiping.disturbance import Disturbance
from skilldsl.wiping.episode import TASK, EpisodeResult, EpisodeSpec, run_episode

#: the goals of issue 6
SUCCESS_GOAL, FORCE_RMS_GOAL = 0.95, 0.20


def paper_experiments(seed: int = 0, force: float = 10.0) -> list[EpisodeSpec]:
    """Experiments 1-3 (see the module docstring)."""
    pushes = (Disturbance(5.5, 1.5, (0.0, 40.0, 0.0)), Disturbance(19.5, 1.5, (-20.0, -35.0, 0.0)))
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
            pushes.append(Disturbance(round(float(rng.uniform(4.0, 30.0)), 2), round(float(rng.uniform(1.0, 2.0)), 2),
                                      (size * np.cos(angle), size * np.sin(angle), 0.0)))
        specs.append(EpisodeSpec(f"random {k}", start=start, end=end, seed=seed * 1000 + k, force=force,
                                 parts=int(rng.integers(10, 13)), disturbances=tuple(pushes)))
    return specs


def _run(args) -> EpisodeResult:
    spec, task_path = args
    return run_episode(spec, task_path)


def _table_row(r: EpisodeResult, force: float) -> str:
    return (f"| {r.name} | {'yes' if r.success else 'no'} | {r.parts_in_zone}/{r.parts} | "
            f"{r.force_rms_error:.2f} ({100 * r.force_rms_error / force:.1f}%) | {r.force_max_error:.2f} | "
            f"{len(r.disturbances)} | {r.recoveries} | {r.duration:.1f} |")


def evaluate_wipe_table(task_path: str | Path = TASK, episodes: int = 20, seed: int = 0, workers: int = 1,
                        out_dir: str | Path = "out/wipe_table", force: float = 10.0) -> dict:
    """Run experiments 1-3 and ``episodes`` random episodes; write and return the report (module docs)."""
    from skilldsl.wiping.figure import plot_paths

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    specs = paper_experiments(seed, force) + random_episodes(episodes, seed, force)
    jobs = [(spec, str(task_path)) for spec in specs]
    if workers > 1:
        with ProcessPoolExecutor(workers) as pool:
            results = list(pool.map(_run, jobs))
    else:
        results = [_run(job) for job in jobs]
    experiments, campaign = results[:3], results[3:]
    figure = plot_paths(experiments, out / "wipe_paths.png")
    rms = np.array([r.force_rms_error for r in campaign]) if campaign else np.zeros(0)
    report = {
        "task": str(task_path), "seed": seed, "force_setpoint": force,
        "experiments": [r.summary() for r in experiments],
        "campaign": {
            "episodes": len(campaign),
            "success_rate": float(np.mean([r.success for r in campaign])) if campaign else float("nan"),
            "parts_in_zone": int(sum(r.parts_in_zone for r in campaign)),
            "parts": int(sum(r.parts for r in campaign)),
            "force_rms_error_mean": float(np.mean(rms)) if rms.size else float("nan"),
            "force_rms_error_worst": float(np.max(rms)) if rms.size else float("nan"),
            "force_max_error_worst": float(max((r.force_max_error for r in campaign), default=float("nan"))),
            "disturbances": int(sum(len(r.disturbances) for r in campaign)),
            "recoveries": int(sum(r.recoveries for r in campaign)),
            "episodes_detail": [r.summary() for r in campaign],
        },
        "figure": str(figure),
    }
    c = report["campaign"]
    report["goals"] = {
        "experiments_succeed": all(r.success for r in experiments),
        "campaign_success_rate_at_least_95%": bool(c["success_rate"] >= SUCCESS_GOAL),
        "force_rms_within_20%": bool(all(r.force_rms_error <= FORCE_RMS_GOAL * force for r in results)),
    }
    (out / "report.json").write_text(json.dumps(report, indent=2, default=float))
    lines = ["| episode | success | parts in zone | force RMS error N (% of set) | max error N | pushes | "
             "recoveries | duration s |", "|---|---|---|---|---|---|---|---|"]
    lines += [_table_row(r, force) for r in results]
    (out / "report.md").write_text("\n".join(lines) + "\n")
    return report
