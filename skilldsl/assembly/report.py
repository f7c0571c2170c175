"""``skilldsl eval tasks/peg_ring.task``: the peg-in-ring campaign, its report and its figures.

:func:`evaluate_peg_ring` runs three campaigns on the same start positions (same seed):

- ``bls``: the task's tree with one BLS learning across all trials (the paper's experiment);
- ``bls_frozen``: the same tree and initial BLS, never updated (what learning adds);
- ``spiral``: the blind baseline, no BLS, a spiral search around the estimate;
- ``bls_wrench_only`` (on request; ``skilldsl eval tasks/peg_ring.task --campaign peg_ring_wrench_only``): the
  paper's exact BLS input, the wrench alone, with its own initial data set collected first;

and writes to ``out_dir``: ``peg_ring_report.json`` (every trial), ``peg_ring_table.md`` (attempts per block
of 10 trials), ``peg_ring_attempts.png`` (attempts per trial) and ``peg_ring_points.png`` (the paper's
Figure 12: initial data points, random start points, the region where an insertion succeeds).
"""

from __future__ import annotations

import json
import tempfile
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from skilldsl.assembly.experiment import (
    BLOCK,
    DEFAULT_TASK,
    results_to_dicts,
    run_blind_baseline,
    run_peg_ring_trials,
    summarise,
)
from skilldsl.files.outputs import write_atomic

CAMPAIGNS = ("bls", "bls_frozen", "spiral")
#: the paper's Table II as far as its text gives it (experiment B): 11.7 attempts on average at first,
#: 3.4 after 20 experiments; the table also shows 5.4, its column is not recoverable from the text.
PAPER = {"first": 11.7, "after_20": 3.4}


def learning_run(name: str, task_path: str, trials: int, seed: int, out_dir: str | None = None,
                 record: str | None = None, max_time: float | None = None, arm=None) -> tuple[str, list[dict]]:
    """One learning run; ``record``: a folder to record the tree's trials into, ``max_time`` [s] the robot-time
    limit of each (the spiral runs no tree), ``arm`` the cell's arm (default the xArm6). ``out_dir``: where
    ``bls_wrench_only`` keeps its initial data set (``peg_ring_init_wrench.csv``); None: a temporary folder,
    removed after the run."""
    run = {"arm": arm} if max_time is None else {"max_time": float(max_time), "arm": arm}
    if name == "bls_wrench_only":
        if out_dir is None:
            with tempfile.TemporaryDirectory(prefix="skilldsl-peg-ring-") as folder:
                return learning_run(name, task_path, trials, seed, folder, record, max_time, arm)
        import skilldsl
        from skilldsl.assembly.experiment import wrench_only_task

        variant = wrench_only_task(skilldsl.load_task(task_path), Path(out_dir) / "peg_ring_init_wrench.csv")
        results = run_peg_ring_trials(trials, seed, variant, progress=False, record=record, **run)
    elif name == "bls":
        results = run_peg_ring_trials(trials, seed, task_path, progress=False, record=record, **run)
    elif name == "bls_frozen":
        results = run_peg_ring_trials(trials, seed, task_path, progress=False, learning=False, record=record,
                                      **run)
    elif name == "spiral":
        results = run_blind_baseline(trials, seed, task_path, progress=False, arm=arm)
    else:
        raise ValueError(f"unknown campaign {name!r}")
    return name, results_to_dicts(results)


def evaluate_peg_ring(task_path: str | Path = DEFAULT_TASK, trials: int = 100, seed: int = 0, workers: int = 1,
                      out_dir: str | Path = "out/peg_ring", campaigns=CAMPAIGNS, split: str = "dev") -> dict:
    """Run the campaigns (in ``workers`` processes) on the start offsets of ``split`` (``dev``: drawn from
    ``seed``, as development did; ``test``: as ``skilldsl eval --split test`` draws them), write the report
    files, return the report dict."""
    from skilldsl.assembly.experiment import TrialResult
    from skilldsl.evaluation.splits import set_seed

    seed = set_seed(split, "peg_ring", seed)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    # the slowest campaign (the blind search) first, so that it overlaps with the others
    jobs = [(name, str(task_path), trials, seed, str(out)) for name in sorted(campaigns, key=lambda n: n != "spiral")]
    if workers > 1:
        with ProcessPoolExecutor(max_workers=min(workers, len(jobs))) as pool:
            done = dict(pool.map(learning_run, *zip(*jobs, strict=True)))
    else:
        done = dict(learning_run(*job) for job in jobs)
    report = {"task": str(task_path), "trials": trials, "seed": seed, "block": BLOCK, "paper": PAPER,
              "campaigns": {}}
    for name in campaigns:
        results = [TrialResult(**{k: v for k, v in r.items() if k != "insertions"}) for r in done[name]]
        report["campaigns"][name] = {"summary": summarise(results), "trials": done[name]}
    write_atomic(out / "peg_ring_report.json", json.dumps(report, indent=1))
    write_atomic(out / "peg_ring_table.md", markdown_table(report))
    plot_attempts(report, out / "peg_ring_attempts.png")
    plot_points(report, task_path, out / "peg_ring_points.png")
    return report


def markdown_table(report: dict) -> str:
    """Average attempts per block of trials, one row per campaign, beside the paper's numbers."""
    campaigns = report["campaigns"]
    n_blocks = max(len(c["summary"]["block_means"]) for c in campaigns.values())
    block = report["block"]
    head = ["campaign"] + [f"{k * block + 1}-{(k + 1) * block}" for k in range(n_blocks)] + ["after 20", "success"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for name, c in campaigns.items():
        s = c["summary"]
        cells = [f"{v:.2f}" for v in s["block_means"]] + [""] * (n_blocks - len(s["block_means"]))
        lines.append(f"| {name} | " + " | ".join(cells) + f" | {s['mean_attempts_after_20']:.2f} | "
                     f"{100 * s['success_rate']:.0f}% |")
    lines.append(f"| paper (Table II) | {report['paper']['first']} | " + " | " * (n_blocks - 1)
                 + f"{report['paper']['after_20']} | |")
    return "\n".join(lines) + "\n"


def plot_attempts(report: dict, path: str | Path) -> None:
    """Attempts per trial for each campaign, with the block means as steps."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 4))
    colors = {"bls": "tab:blue", "bls_frozen": "tab:orange", "spiral": "tab:gray"}
    block = report["block"]
    for name, c in report["campaigns"].items():
        attempts = [t["attempts"] for t in c["trials"]]
        x = np.arange(1, len(attempts) + 1)
        ax.plot(x, attempts, ".", color=colors.get(name), alpha=0.5)
        means = c["summary"]["block_means"]
        edges = np.arange(len(means) + 1) * block + 0.5
        ax.stairs(means, edges, color=colors.get(name), linewidth=2, label=f"{name} (block mean)")
    ax.set_yscale("symlog", linthresh=5)
    ax.set_xlabel("trial")
    ax.set_ylabel("attempts until inserted")
    ax.set_title("Peg-in-ring: attempts per trial")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_learning_curves(curves: dict[str, list[float]], path: str | Path, block: int = BLOCK,
                         paper: dict | None = None) -> None:
    """Average attempts per block of trials, one line per named curve (several campaigns or seeds)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4))
    for name, means in curves.items():
        ax.plot(np.arange(1, len(means) + 1) * block, means, "o-", label=name)
    if paper:
        ax.plot([block], [paper["first"]], "k*", markersize=10, label="paper: first experiments")
        ax.axhline(paper["after_20"], color="k", linestyle=":", label="paper: after 20 experiments")
    ax.set_xlabel("trials")
    ax.set_yscale("log")
    ax.set_ylabel(f"mean attempts per block of {block} (log scale)")
    ax.set_title("Peg-in-ring learning curve")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_points(report: dict, task_path: str | Path, path: str | Path) -> None:
    """The paper's Figure 12: initial data points (blue), start points (red), the success region (green)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    import skilldsl
    from skilldsl.assembly.geometry import PegRingGeometry
    from skilldsl.nodes.bls import load_policy_data

    task = skilldsl.load_task(task_path)
    policy = task.policy("ring")
    _, labels = load_policy_data(Path(task.path).parent / policy.data, list(policy.outputs))
    geometry = PegRingGeometry()
    fig, ax = plt.subplots(figsize=(5.5, 5.5))
    clearance = geometry.ring.inner_radius - geometry.peg.radius
    ax.add_patch(plt.Circle((0, 0), clearance * 1e3, color="tab:green", alpha=0.3,
                            label="within the 1 mm clearance"))
    trials = report["campaigns"].get("bls", next(iter(report["campaigns"].values())))["trials"]
    later = np.array([p for t in trials for p in t["points"][1:]]) * 1e3
    if len(later):
        ax.plot(later[:, 0], later[:, 1], ".", color="0.6", markersize=3, label="BLS-guided insertions")
    starts = np.array([t["start_offset"] for t in trials]) * 1e3
    ax.plot(starts[:, 0], starts[:, 1], ".", color="tab:red", label="random start points")
    ax.plot(-labels[:, 0] * 1e3, -labels[:, 1] * 1e3, "o", color="tab:blue", label="initial data points")
    ax.set_aspect("equal")
    ax.set_xlabel("x from the ring centre [mm]")
    ax.set_ylabel("y from the ring centre [mm]")
    ax.set_title("Peg-in-ring insertion points (cf. paper Fig. 12)")
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
