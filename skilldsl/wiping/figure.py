"""The paper's Figure 7: the end-effector path of each experiment, coloured by the skill that was running
(grey: skill 1 ``wipe_reach``, yellow: skill 2 ``wipe_leave``, blue: skill 3 ``wipe``), disturbances red."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

COLORS = {"wipe_reach": "0.55", "wipe_leave": "#e6b800", "wipe": "#1f5fbf"}


@dataclass
class PathRecord:
    """What the figure needs of an episode: ``path`` (N, 4) [t, x, y, z], ``segments`` (node, start, end,
    status) and ``disturbances`` (start, end) [s from the start of the run]."""

    name: str
    success: bool
    parts_in_zone: int
    parts: int
    path: np.ndarray
    segments: list
    disturbances: list


def _label_at(segments, times: np.ndarray) -> np.ndarray:
    labels = np.full(len(times), "", dtype=object)
    for node, start, end, _ in segments:
        if node in COLORS:
            labels[(times >= start) & (times <= end)] = node
    return labels


def plot_paths(results, path: str | Path) -> Path:
    """One 3-D panel per :class:`PathRecord` (or episode result; pad path [m]); saves a PNG at ``path``."""
    fig = plt.figure(figsize=(5 * len(results), 4.6))
    for k, result in enumerate(results):
        ax = fig.add_subplot(1, len(results), k + 1, projection="3d")
        samples = result.path
        t, xyz = samples[:, 0], samples[:, 1:]
        labels = _label_at(result.segments, t)
        for skill, color in COLORS.items():
            mask = labels == skill
            ax.scatter(xyz[mask, 0], xyz[mask, 1], xyz[mask, 2], s=1.5, c=color, label=skill)
        for start, end in result.disturbances:
            mask = (t >= start) & (t <= end)
            ax.scatter(xyz[mask, 0], xyz[mask, 1], xyz[mask, 2], s=6, c="red")
        ax.set_title(f"{result.name}: {'success' if result.success else 'failure'}, "
                     f"{result.parts_in_zone}/{result.parts} parts")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.set_zlabel("pad z [m]")
        if k == 0:
            ax.legend(loc="upper left", fontsize=7, markerscale=5)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
