"""Campaign figures (PNG, matplotlib's Agg backend: no display needed).

- :func:`trajectories_figure`: the TCP paths each encoder generated (top view and side view), one panel
  per encoder, coloured by skill, solid when the run succeeded and dotted when it failed;
- :func:`scenario_figure`: per study scenario, how far each encoder got with each task variant, and the
  TSR on each other scene set (random, disturbed);
- :func:`demonstrations_figure`: the demonstrations of each skill folder, x/y/z against time (like the
  study's Figure 4).
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402 - after selecting the backend
import numpy as np  # noqa: E402

SKILL_COLOURS = {"pick": "tab:blue", "place": "tab:orange", "pour": "tab:green", "other": "tab:gray"}
#: axis limits [m]: the cell's workspace (a diverging rollout leaves the panel instead of rescaling it)
LIMITS = {"x": (0.1, 0.7), "y": (-0.4, 0.4), "z": (-0.02, 0.6)}


def _runs_by_encoder(outcomes: list[dict], tested_only: bool) -> dict[str, list[dict]]:
    """Runs with a trajectory by encoder; ``tested_only`` keeps the runs of the skill under test (a
    generalisation trial's ``options.skill``), not its setup skills, which ran with the task's encoders."""
    runs: dict[str, list[dict]] = {}
    for o in outcomes:
        if o.get("status") != "ok":
            continue
        tested = o["spec"].get("options", {}).get("skill") if tested_only else None
        for run in o.get("runs", []):
            if run.get("trajectory") and (tested is None or run["skill"] == tested):
                runs.setdefault(o["spec"]["encoder"], []).append(run)
    return runs


def trajectories_figure(outcomes: list[dict], path: Path, title: str, max_runs: int = 60,
                        tested_only: bool = False) -> Path | None:
    """Generated TCP paths per encoder (top view x-y above, side view x-z below); None if there are none."""
    runs = _runs_by_encoder(outcomes, tested_only)
    if not runs:
        return None
    encoders = list(runs)
    figure, axes = plt.subplots(2, len(encoders), figsize=(3.6 * len(encoders), 6.4), squeeze=False)
    for column, encoder in enumerate(encoders):
        top, side = axes[0][column], axes[1][column]
        for run in runs[encoder][:max_runs]:
            xyz = np.asarray(run["trajectory"])
            style = dict(color=SKILL_COLOURS.get(run["kind"], "tab:gray"), lw=0.9,
                         ls="-" if run["success"] else ":", alpha=0.8)
            top.plot(xyz[:, 0], xyz[:, 1], **style)
            side.plot(xyz[:, 0], xyz[:, 2], **style)
        top.set_title(encoder)
        top.set(xlabel="x [m]", ylabel="y [m]", xlim=LIMITS["x"], ylim=LIMITS["y"])
        side.set(xlabel="x [m]", ylabel="z [m]", xlim=LIMITS["x"], ylim=LIMITS["z"])
    handles = [plt.Line2D([], [], color=c, label=k) for k, c in SKILL_COLOURS.items() if k != "other"]
    handles += [plt.Line2D([], [], color="k", ls=":", label="failed")]
    figure.legend(handles=handles, loc="upper right", fontsize=8)
    figure.suptitle(title)
    return _save(figure, path)


def scenario_figure(summary: dict, path: Path) -> Path | None:
    """Left: how far each (task, encoder) got in each study scenario; right: TSR per encoder and task on
    each other scene set (random scenes, disturbed scenes)."""
    scenarios = summary.get("study_scenarios") or {}
    bar_sets = {name: cells for name, cells in summary.get("cells", {}).items() if name != "study" and cells}
    if not scenarios and not bar_sets:
        return None
    figure, axes = plt.subplots(1, 1 + max(1, len(bar_sets)), figsize=(7 + 4.5 * max(1, len(bar_sets)), 4.2),
                                gridspec_kw={"width_ratios": [3] + [2] * max(1, len(bar_sets))})
    _scenario_grid(axes[0], scenarios)
    if not bar_sets:
        axes[1].axis("off")
    for axis, (name, cells) in zip(axes[1:], bar_sets.items(), strict=False):
        _tsr_bars(axis, cells, f"{name} scenes")
    return _save(figure, path)


def _scenario_grid(axis, scenarios: dict) -> None:
    from skilldsl.evaluation.progress import PROGRESS

    if not scenarios:
        axis.axis("off")
        return
    names = list(scenarios)
    columns: list[str] = []
    for by_key in scenarios.values():
        columns += [k for k in by_key if k not in columns]
    grid = np.array([[scenarios[n].get(c, 0) for c in columns] for n in names], dtype=float)
    colours = matplotlib.colors.ListedColormap(["#777777", "#d73027", "#fc8d59", "#fee08b", "#c2a5cf", "#1a9850"])
    axis.imshow(grid, cmap=colours, vmin=-0.5, vmax=len(PROGRESS) - 0.5, aspect="auto")
    axis.set_xticks(range(len(columns)), columns, rotation=60, ha="right", fontsize=7)
    axis.set_yticks(range(len(names)), names)
    for (row, column), value in np.ndenumerate(grid):
        axis.text(column, row, PROGRESS[int(value)].split()[0], ha="center", va="center", fontsize=6)
    axis.set_title("study scenarios: first failed skill")


def _tsr_bars(axis, cells: dict, title: str) -> None:
    variants = list(cells)
    encoders = sorted({e for v in cells.values() for e in v})
    width = 0.8 / len(variants)
    for i, variant in enumerate(variants):
        rates = [cells[variant][e]["tsr"] / cells[variant][e]["total"]
                 if e in cells[variant] and cells[variant][e]["total"] else 0.0 for e in encoders]
        axis.bar(np.arange(len(encoders)) + i * width, rates, width, label=variant)
    axis.set_xticks(np.arange(len(encoders)) + width * (len(variants) - 1) / 2, encoders)
    axis.set_ylim(0, 1)
    axis.set_ylabel("TSR")
    axis.set_title(title)
    axis.legend(fontsize=8)


def demonstrations_figure(skill_folders: list[Path], path: Path) -> Path | None:
    """x, y, z [m] of every demonstration against time, one column per skill folder."""
    from skilldsl.skills.folder import Skill

    skills = []
    for folder in skill_folders:
        try:
            skill = Skill.load(folder)
            skills.append((skill.name, skill.demos()))
        except Exception:  # noqa: BLE001 - a folder without readable demonstrations is left out
            continue
    if not skills:
        return None
    figure, axes = plt.subplots(3, len(skills), figsize=(4 * len(skills), 6.5), squeeze=False, sharex="col")
    for column, (name, demos) in enumerate(skills):
        for demo in demos:
            for row in range(3):
                axes[row][column].plot(demo.t, demo.position[:, row], lw=0.9)
        axes[0][column].set_title(f"{name.upper()} ({len(demos)} demonstrations)")
        axes[2][column].set_xlabel("t [s]")
        for row, label in enumerate("xyz"):
            axes[row][column].set_ylabel(f"{label} [m]")
    return _save(figure, path)


def generalisation_plots(outcomes: list[dict], summary: dict, folder: Path) -> list[Path]:
    paths = [trajectories_figure(outcomes, Path(folder) / "generalisation_trajectories.png",
                                 "generated TCP paths from unseen start and goal poses", tested_only=True)]
    return [p for p in paths if p is not None]


def task_plots(outcomes: list[dict], summary: dict, folder: Path) -> list[Path]:
    folder = Path(folder)
    paths = [scenario_figure(summary, folder / "task_scenarios.png")]
    study = [o for o in outcomes if o.get("spec", {}).get("options", {}).get("scene_set") == "study"]
    paths.append(trajectories_figure(study, folder / "task_trajectories.png", "POUR_DRINK on the study scenarios"))
    return [p for p in paths if p is not None]


def _save(figure, path: Path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)
    return path
