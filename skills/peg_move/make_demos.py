"""Regenerate the analytic demonstrations of the ``peg_move`` skill: four straight minimum-jerk moves of the
tool pointing down (2 cm in 1 s: down, up, along x, along y), sampled at 50 Hz, gripper open."""

from pathlib import Path

import numpy as np

from skilldsl.demos import Trajectory, save_demo

DOWN = (1.0, 0.0, 0.0, 0.0)   # tool z axis pointing down (180 deg about x), xyzw


def minimum_jerk(start, goal, duration: float = 1.0, rate_hz: float = 50.0) -> Trajectory:
    t = np.arange(0.0, duration + 1e-9, 1.0 / rate_hz)
    s = t / duration
    blend = 10 * s**3 - 15 * s**4 + 6 * s**5
    position = np.asarray(start) + blend[:, None] * (np.asarray(goal) - np.asarray(start))
    return Trajectory(t, position, np.tile(DOWN, (len(t), 1)), np.ones(len(t)))


if __name__ == "__main__":
    folder = Path(__file__).parent / "demos"
    start = np.array([0.40, 0.0, 0.08])
    for i, step in enumerate(((0, 0, -0.02), (0, 0, 0.02), (0.02, 0, 0), (0, 0.02, 0)), start=1):
        save_demo(minimum_jerk(start, start + np.asarray(step)), folder / f"demo_{i:02d}.csv")
