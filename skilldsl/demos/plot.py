"""A figure of a skill's demonstrations (``skilldsl demos plot``; PNG through matplotlib's Agg backend).

Left, the TCP paths from above (x-y) and from the side (x-z), each demonstration's start a circle and its end a
cross; right, x, y, z [m], the orientation's angle from the first demonstration's start [deg] and the gripper
opening against time. One colour per demonstration, in file order, with its file name in the legend.
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np

from skilldsl.demos.trajectory import Trajectory
from skilldsl.files.outputs import write_atomic
from skilldsl.geometry import angle_between_deg


def demonstrations_plot(demos: list[tuple[str, Trajectory]], path, title: str) -> Path:
    """Draw ``demos`` ((label, trajectory) pairs) into the PNG ``path``; returns it."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure = plt.figure(figsize=(12, 7.5))
    grid = figure.add_gridspec(5, 2, width_ratios=(1.0, 1.3))
    top, side = figure.add_subplot(grid[0:3, 0]), figure.add_subplot(grid[3:5, 0])
    rows = [figure.add_subplot(grid[i, 1]) for i in range(5)]
    reference = demos[0][1].quaternion[0]
    colours = plt.get_cmap("tab10" if len(demos) <= 10 else "viridis")
    for index, (label, demo) in enumerate(demos):
        colour = colours(index % 10 if len(demos) <= 10 else index / max(len(demos) - 1, 1))
        for axis, (a, b) in ((top, (0, 1)), (side, (0, 2))):
            axis.plot(demo.position[:, a], demo.position[:, b], color=colour, lw=1.0,
                      label=label if axis is top else None)
            axis.plot(*demo.position[0, [a, b]], "o", color=colour, ms=4)
            axis.plot(*demo.position[-1, [a, b]], "x", color=colour, ms=6)
        t = demo.t - demo.t[0]
        for row in range(3):
            rows[row].plot(t, demo.position[:, row], color=colour, lw=0.9)
        rows[3].plot(t, angle_between_deg(np.broadcast_to(reference, demo.quaternion.shape), demo.quaternion),
                     color=colour, lw=0.9)
        rows[4].plot(t, demo.gripper, color=colour, lw=0.9)
    top.set(xlabel="x [m]", ylabel="y [m]", title="from above")
    side.set(xlabel="x [m]", ylabel="z [m]", title="from the side")
    for axis in (top, side):
        axis.set_aspect("equal", adjustable="datalim")
        axis.grid(alpha=0.3)
    top.legend(fontsize=7, loc="best")
    for row, label in zip(rows, ("x [m]", "y [m]", "z [m]", "turn [deg]", "gripper"), strict=True):
        row.set_ylabel(label)
        row.grid(alpha=0.3)
    rows[-1].set(xlabel="t [s]", ylim=(-0.05, 1.05))
    figure.suptitle(title)
    figure.tight_layout()
    png = io.BytesIO()
    figure.savefig(png, format="png", dpi=100)
    plt.close(figure)
    write_atomic(path, png.getvalue())
    return Path(path)
