"""Analytic, deterministic demonstration sets and skill folders built from them (shared test helpers).

Every demonstration is a minimum-jerk motion from a start to a goal position with a smooth via-point bump
(a lift along z, zero velocity and acceleration at both ends), an orientation that turns about the world z
axis with the same minimum-jerk profile from a gripper-down orientation with a temporary tilt about the
tool x axis, and a gripper that closes smoothly late in the motion (a PICK-like skill). Five
demonstrations differ in start, goal, bump height, rotation and duration.

Used by tests/conftest.py (fixtures) and importable from tests as ``from analytic_demos import ...``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from skilldsl.demos import Trajectory, save_demo

#: gripper pointing down: 180 deg about world x
DOWN = Rotation.from_euler("x", 180, degrees=True)


def minimum_jerk(tau: np.ndarray) -> np.ndarray:
    """Minimum-jerk blend 10 tau^3 - 15 tau^4 + 6 tau^5 from 0 to 1 (zero velocity/acceleration at ends)."""
    return 10 * tau**3 - 15 * tau**4 + 6 * tau**5


def bump(tau: np.ndarray) -> np.ndarray:
    """Smooth bump 64 tau^3 (1 - tau)^3: 0 at both ends with zero slope and curvature, 1 at tau = 0.5."""
    return 64 * tau**3 * (1 - tau) ** 3


def analytic_demo(start, goal, duration: float = 2.0, lift: float = 0.05, yaw_deg: float = 30.0,
                  tilt_deg: float = 8.0, dt: float = 0.01, close_at: float = 0.7) -> Trajectory:
    """One analytic demonstration sampled every ``dt`` [s] (positions in m, angles in deg).

    The orientation turns by ``yaw_deg`` about world z (minimum jerk) and tilts temporarily by up to
    ``tilt_deg`` about the tool x axis (a bump); the gripper closes from ``close_at`` of the motion on.
    """
    t = np.arange(0.0, duration + 1e-9, dt)
    tau = t / t[-1]
    s = minimum_jerk(tau)
    start, goal = np.asarray(start, dtype=float), np.asarray(goal, dtype=float)
    position = start + np.outer(s, goal - start)
    position[:, 2] += lift * bump(tau)
    turn = Rotation.from_euler("z", (yaw_deg * s)[:, None], degrees=True)
    tilt = Rotation.from_euler("x", (tilt_deg * bump(tau))[:, None], degrees=True)
    quaternion = (turn * DOWN * tilt).as_quat()
    closing = np.clip((tau - close_at) / (1 - close_at), 0.0, 1.0)
    gripper = 1.0 - minimum_jerk(closing)
    return Trajectory(t, position, quaternion, gripper)


DEMO_SPECS = (
    # start, goal, duration [s], lift [m], yaw [deg]
    ((0.30, -0.10, 0.20), (0.45, 0.10, 0.05), 2.0, 0.06, 30.0),
    ((0.32, -0.12, 0.22), (0.47, 0.08, 0.06), 2.2, 0.05, 25.0),
    ((0.28, -0.08, 0.19), (0.44, 0.12, 0.04), 1.9, 0.07, 35.0),
    ((0.31, -0.06, 0.21), (0.43, 0.11, 0.05), 2.1, 0.06, 28.0),
    ((0.29, -0.11, 0.20), (0.46, 0.09, 0.06), 2.3, 0.05, 32.0),
)


def make_demos(n: int = 5) -> list[Trajectory]:
    """The first ``n`` (<= 5) demonstrations of :data:`DEMO_SPECS`."""
    return [analytic_demo(s, g, duration=d, lift=h, yaw_deg=y) for s, g, d, h, y in DEMO_SPECS[:n]]


def write_skill(folder: Path, demos: list[Trajectory], yaml_text: str | None = None) -> Path:
    """A skill folder ``folder`` with ``skill.yaml`` and ``demos/demo_XX.csv``; returns ``folder``."""
    folder.mkdir(parents=True, exist_ok=True)
    for i, demo in enumerate(demos):
        save_demo(demo, folder / "demos" / f"demo_{i:02d}.csv")
    if yaml_text is None:
        yaml_text = SKILL_YAML.format(name=folder.name)
    (folder / "skill.yaml").write_text(yaml_text)
    return folder


SKILL_YAML = """\
name: {name}
description: analytic pick-like motions for tests
encoder: gcbc
gripper_scale: unit
demos: demos
encoders:
  gcbc:
    epochs: 60
    hidden: [32, 32]
    verbose: false
"""
