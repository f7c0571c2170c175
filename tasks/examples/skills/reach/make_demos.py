"""Regenerate the analytic demonstrations of the example ``reach`` skill (three minimum-jerk reaches)."""

from pathlib import Path

import numpy as np

from skilldsl.demos import Trajectory, save_demo


def minimum_jerk(start, goal, duration: float = 2.0, rate_hz: float = 50.0) -> Trajectory:
    t = np.arange(0.0, duration + 1e-9, 1.0 / rate_hz)
    s = t / duration
    blend = 10 * s**3 - 15 * s**4 + 6 * s**5
    position = np.asarray(start) + blend[:, None] * (np.asarray(goal) - np.asarray(start))
    quaternion = np.tile([1.0, 0.0, 0.0, 0.0], (len(t), 1))  # gripper pointing down
    return Trajectory(t, position, quaternion, np.ones(len(t)))


if __name__ == "__main__":
    folder = Path(__file__).parent / "demos"
    pairs = [((0.30, -0.10, 0.30), (0.45, 0.10, 0.15)), ((0.35, 0.05, 0.32), (0.40, -0.15, 0.12)),
             ((0.25, 0.00, 0.28), (0.50, 0.05, 0.18))]
    for i, (start, goal) in enumerate(pairs, start=1):
        save_demo(minimum_jerk(start, goal), folder / f"demo_{i:02d}.csv")
