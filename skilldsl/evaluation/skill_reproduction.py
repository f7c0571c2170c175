"""Reproduction of a skill's demonstrations: metrics per encoder (Tables II-IV of the study) and a plot.

Every demonstration is regenerated from its own start and goal poses with its own duration; the
reproduction is compared with the demonstration by RMSE of position and orientation, Hausdorff distance
and integrated squared jerk (:mod:`skilldsl.evaluation.metrics`), and the table reports the mean over demonstrations::

    report = reproduce(Skill.load("skills/pick"), ["dmp", "gmr", "gcbc"])
    print(format_table(report))
    plot_reproductions(report, "pick.png")
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from skilldsl.demos import Trajectory
from skilldsl.errors import UserError
from skilldsl.evaluation.metrics import ALIGNMENTS, hausdorff, jerk, rmse_orientation_deg, rmse_position
from skilldsl.files.outputs import AtomicFile
from skilldsl.skills.folder import Skill

#: (key, label, unit) of each reported metric, in table order
METRICS = (
    ("rmse_pos", "RMSE_pos", "m"),
    ("rmse_ori", "RMSE_ori", "deg"),
    ("d_h", "d_H", "m"),
    ("jerk", "J", "m^2/s^5"),
)


@dataclass
class EncoderReproduction:
    """Reproductions of every demonstration by one encoder and their per-demonstration metrics."""

    encoder: str
    trajectories: list[Trajectory]
    metrics: list[dict[str, float]]

    def mean(self) -> dict[str, float]:
        """Mean of each metric over the demonstrations."""
        return {key: float(np.mean([m[key] for m in self.metrics])) for key, _, _ in METRICS}


@dataclass
class ReproductionReport:
    """The demonstrations of a skill and each encoder's reproductions of them."""

    skill: str
    demos: list[Trajectory]
    demo_names: list[str]
    encoders: list[EncoderReproduction] = field(default_factory=list)
    align: str = "phase"

    def as_dict(self) -> dict:
        """JSON-ready summary: per encoder the mean and per-demonstration metrics, plus units."""
        return {
            "skill": self.skill,
            "demos": self.demo_names,
            "align": self.align,
            "units": {key: unit for key, _, unit in METRICS},
            "demo_jerk": [jerk(d) for d in self.demos],
            "encoders": {
                r.encoder: {"mean": r.mean(),
                            "per_demo": [dict(m, demo=n) for m, n in zip(r.metrics, self.demo_names, strict=True)]}
                for r in self.encoders
            },
        }


def reproduction_metrics(demo: Trajectory, generated: Trajectory, align: str = "phase") -> dict[str, float]:
    """The four reproduction metrics of ``generated`` against ``demo`` (J is that of the reproduction);
    ``align`` (``"phase"`` or ``"time"``) pairs the samples of the RMSEs (see :mod:`skilldsl.evaluation.metrics`)."""
    return {
        "rmse_pos": rmse_position(demo, generated, align),
        "rmse_ori": rmse_orientation_deg(demo, generated, align),
        "d_h": hausdorff(demo, generated),
        "jerk": jerk(generated),
    }


def reproduce(skill: Skill, encoders: list[str], overrides: dict[str, dict] | None = None,
              train_if_missing: bool = True, align: str = "phase") -> ReproductionReport:
    """Regenerate every demonstration of ``skill`` with each encoder (trained on first use).

    ``overrides`` optionally maps encoder names to hyperparameters used instead of the skill's; ``align``
    is how generated and demonstrated samples are paired for the RMSEs (``"phase"`` or ``"time"``).
    """
    if align not in ALIGNMENTS:
        raise UserError(f"align must be one of {', '.join(ALIGNMENTS)}, got {align!r}")
    demos = skill.demos()
    report = ReproductionReport(skill.name, demos, [f.name for f in skill.demo_files()], align=align)
    for name in encoders:
        encoder = skill.encoder(name, (overrides or {}).get(name), train_if_missing=train_if_missing)
        trajectories = [encoder.generate(d.start, d.goal, duration=d.duration, dt=skill.dt) for d in demos]
        metrics = [reproduction_metrics(d, g, align) for d, g in zip(demos, trajectories, strict=True)]
        report.encoders.append(EncoderReproduction(name, trajectories, metrics))
    return report


def format_table(report: ReproductionReport) -> str:
    """The reproduction table: one row per metric, one column per encoder (means over demonstrations)."""
    names = [r.encoder for r in report.encoders]
    means = [r.mean() for r in report.encoders]
    header = ["", "Unit", *names]
    rows = [[label, f"[{unit}]", *(_number(m[key]) for m in means)] for key, label, unit in METRICS]
    widths = [max(len(row[i]) for row in [header, *rows]) for i in range(len(header))]
    lines = [f"{report.skill} - reproduction metrics (mean over {len(report.demos)} demonstrations, "
             f"aligned by {report.align})"]
    for row in [header, *rows]:
        cells = [row[0].ljust(widths[0]), row[1].ljust(widths[1])]
        cells += [cell.rjust(width) for cell, width in zip(row[2:], widths[2:], strict=True)]
        lines.append("  ".join(cells).rstrip())
    return "\n".join(lines)


def _number(value: float) -> str:
    if not np.isfinite(value):
        return str(value)
    return f"{value:.4f}" if abs(value) < 1000 else f"{value:.1f}"


def plot_reproductions(report: ReproductionReport, path) -> None:
    """PNG of the demonstrations (black) against each encoder's reproductions: a 3-D view and xy, xz views."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    figure = Figure(figsize=(15, 5), dpi=100)
    FigureCanvasAgg(figure)
    axes_3d = figure.add_subplot(1, 3, 1, projection="3d")
    axes_xy = figure.add_subplot(1, 3, 2)
    axes_xz = figure.add_subplot(1, 3, 3)
    colours = [f"C{i}" for i in range(len(report.encoders))]
    for i, demo in enumerate(report.demos):
        _draw(axes_3d, axes_xy, axes_xz, demo.position, "k", "-", "demonstration" if i == 0 else None)
    for colour, reproduction in zip(colours, report.encoders, strict=True):
        for i, trajectory in enumerate(reproduction.trajectories):
            _draw(axes_3d, axes_xy, axes_xz, trajectory.position, colour, "--",
                  reproduction.encoder if i == 0 else None)
    axes_3d.set(xlabel="x [m]", ylabel="y [m]", zlabel="z [m]", title=f"{report.skill}: 3-D")
    axes_xy.set(xlabel="x [m]", ylabel="y [m]", title="top view (xy)")
    axes_xz.set(xlabel="x [m]", ylabel="z [m]", title="side view (xz)")
    for axes in (axes_xy, axes_xz):
        axes.set_aspect("equal", adjustable="datalim")
        axes.grid(True, alpha=0.3)
    axes_xy.legend(loc="best", fontsize="small")
    figure.tight_layout()
    with AtomicFile(path) as handle:
        figure.savefig(handle, format="png")


def _draw(axes_3d, axes_xy, axes_xz, position: np.ndarray, colour: str, style: str, label: str | None) -> None:
    axes_3d.plot(position[:, 0], position[:, 1], position[:, 2], color=colour, linestyle=style, linewidth=1)
    axes_xy.plot(position[:, 0], position[:, 1], color=colour, linestyle=style, linewidth=1, label=label)
    axes_xz.plot(position[:, 0], position[:, 2], color=colour, linestyle=style, linewidth=1)
