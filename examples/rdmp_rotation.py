"""Plain DMP against the rotation/shape-scaling DMP for a goal rotated by 90 deg about z.

The comparison of figure 3 of the skill-transfer paper: a demonstration from A to B with a lateral S-wave and
a lift is learned by ``dmp`` and ``rdmp``; both generate a motion from A to B', B rotated by 90 deg about the
vertical through A. The plain DMP, whose forcing term acts per world axis, distorts the shape; the rdmp
reproduces the demonstration rotated. The other panels show the shape in the frame of each motion
(progress along start->goal, width across it, height), including the rdmp's shape scaling (width b, height c).

Run:  python examples/rdmp_rotation.py [output.png]   (default docs/figures/rdmp_rotation.png)
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy.spatial.transform import Rotation  # noqa: E402

from skilldsl.demos import Trajectory  # noqa: E402
from skilldsl.encoders import make_encoder  # noqa: E402
from skilldsl.geometry import Pose  # noqa: E402

OUTPUT = Path(__file__).resolve().parents[1] / "docs" / "figures" / "rdmp_rotation.png"


def demonstration(duration: float = 2.0, dt: float = 0.01) -> Trajectory:
    """0.3 m along x (minimum jerk) with a 6 cm S-wave along y and a 5 cm lift along z."""
    t = np.arange(0.0, duration + 1e-9, dt)
    u = t / t[-1]
    s = 10 * u**3 - 15 * u**4 + 6 * u**5
    position = np.array([0.3, 0.0, 0.2]) + np.outer(s, [0.3, 0.0, 0.0])
    position[:, 1] += 0.06 * np.sin(2 * np.pi * s)
    position[:, 2] += 0.05 * 64 * u**3 * (1 - u) ** 3
    quaternion = Rotation.from_euler("x", 180, degrees=True).as_quat()
    return Trajectory(t, position, np.tile(quaternion, (len(t), 1)), np.ones_like(t))


def main(output: Path = OUTPUT) -> Path:
    demo = demonstration()
    turn = Rotation.from_euler("z", 90, degrees=True)
    start = demo.position[0]
    goal = Pose(start + turn.apply(demo.position[-1] - start), demo.goal.quaternion)
    expected = start + turn.apply(demo.position - start)

    dmp = make_encoder("dmp").fit([demo])
    rdmp = make_encoder("rdmp").fit([demo])
    plain = dmp.generate(demo.start, goal, duration=demo.duration, dt=0.01)
    rotated = rdmp.generate(demo.start, goal, duration=demo.duration, dt=0.01)
    scaled = rdmp.generate(demo.start, goal, duration=demo.duration, dt=0.01, shape_scale=(0.5, 2.0))

    n = len(demo)
    error_dmp = np.linalg.norm(plain.position[:n] - expected, axis=1).max()
    error_rdmp = np.linalg.norm(rotated.position[:n] - expected, axis=1).max()

    fig, (top, width, height) = plt.subplots(1, 3, figsize=(16, 5))
    top.plot(*demo.position[:, :2].T, "k-", lw=2, label="demonstration A→B")
    top.plot(*expected[:, :2].T, color="0.6", lw=6, alpha=0.5, label="demonstration rotated 90° (target)")
    top.plot(*plain.position[:, :2].T, "C3-", label=f"dmp (max dev. {1000 * error_dmp:.0f} mm)")
    top.plot(*rotated.position[:, :2].T, "C0--", lw=2, label=f"rdmp (max dev. {1000 * error_rdmp:.1f} mm)")
    for p, name in ((start, "A"), (demo.position[-1], "B"), (goal.position, "B'")):
        top.plot(*p[:2], "ko", ms=4)
        top.annotate(name, p[:2], textcoords="offset points", xytext=(5, 5))
    top.set(xlabel="x [m]", ylabel="y [m]", title="top view: goal B' = B rotated 90° about z through A")
    top.set_aspect("equal", adjustable="datalim")
    top.legend(fontsize=8, loc="lower left")

    # the shape in the frame of each motion: progress along start->goal, width across it, height (z)
    def frame_coordinates(positions: np.ndarray, target: np.ndarray) -> np.ndarray:
        e1 = (target - start) / np.linalg.norm(target - start)
        e2 = np.cross([0.0, 0.0, 1.0], e1)
        return (positions - start) @ np.column_stack([e1, e2, [0.0, 0.0, 1.0]])

    curves = ((demo.position, demo.position[-1], dict(color="k", lw=2), "demonstration (its own frame)"),
              (plain.position, goal.position, dict(color="C3"), "dmp to B'"),
              (rotated.position, goal.position, dict(color="C0", ls="--", lw=2), "rdmp to B'"),
              (scaled.position, goal.position, dict(color="C2", lw=2), "rdmp to B', shape_scale (b=0.5, c=2)"))
    for positions, target, style, label in curves:
        local = frame_coordinates(positions, target)
        width.plot(local[:, 0], local[:, 1], label=label, **style)
        height.plot(local[:, 0], local[:, 2], label=label, **style)
    width.set(xlabel="progress along start→goal [m]", ylabel="width (left of the motion) [m]",
              title="shape across the motion: width")
    height.set(xlabel="progress along start→goal [m]", ylabel="height above start [m]",
               title="shape across the motion: height")
    height.set_ylim(top=1.45 * height.get_ylim()[1])  # room for the legend above the curves
    for ax in (width, height):
        ax.axhline(0.0, color="0.8", lw=0.8, zorder=0)
        ax.legend(fontsize=8, loc="upper left")

    fig.tight_layout()
    output.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(output, dpi=110)
    plt.close(fig)
    print(f"wrote {output}: max deviation from the rotated demonstration: dmp {1000 * error_dmp:.1f} mm, "
          f"rdmp {1000 * error_rdmp:.2f} mm")
    return output


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else OUTPUT)
