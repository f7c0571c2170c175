"""Human-like demonstration motions: smooth paths through via points with a minimum-jerk time law.

A person guiding the arm moves through a few via points without stopping at them, starts and ends at rest
and trembles slightly. :func:`via_point_motion` builds such a motion: a C2 spline through the via points in
a path parameter u, traversed with the minimum-jerk law u(t) = 10 tau^3 - 15 tau^4 + 6 tau^5 (zero velocity
and acceleration at both ends), orientation interpolated by SLERP keyed to the same parameter, plus
band-limited tremor that vanishes at the end points so the demonstrated start and goal are exact.
"""

from __future__ import annotations

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.ndimage import gaussian_filter1d
from scipy.spatial.transform import Rotation, Slerp

from skilldsl.demos import Trajectory
from skilldsl.geometry import Pose


def minimum_jerk(tau: np.ndarray) -> np.ndarray:
    """The minimum-jerk time law on tau in [0, 1]: 10 tau^3 - 15 tau^4 + 6 tau^5."""
    tau = np.clip(tau, 0.0, 1.0)
    return tau**3 * (10.0 - 15.0 * tau + 6.0 * tau**2)


def via_point_motion(
    via: list[Pose],
    duration: float,
    dt: float = 0.02,
    gripper: tuple[float, float] = (1.0, 1.0),
    gripper_switch: float | None = None,
    tremor_m: float = 0.0,
    tremor_deg: float = 0.0,
    rng: np.random.Generator | None = None,
) -> Trajectory:
    """A smooth motion through ``via`` poses lasting ``duration`` [s], sampled every ``dt`` [s].

    ``gripper`` gives the opening before and after ``gripper_switch`` (a phase in [0, 1]; None keeps the
    first value), switched over 0.5 s like a real gripper. ``tremor_m`` / ``tremor_deg`` are the standard
    deviations of the hand tremor (band-limited to a few Hz).
    """
    if len(via) < 2:
        raise ValueError("a motion needs at least two via points")
    t = np.arange(0.0, duration + 1e-9, dt)
    u = minimum_jerk(t / duration)
    knots = _chord_length_knots([p.position for p in via])
    position = CubicSpline(knots, np.array([p.position for p in via]), bc_type="clamped")(u)
    orientation = Slerp(knots, Rotation.from_quat([p.quaternion for p in via]))(u)
    if rng is not None and (tremor_m > 0 or tremor_deg > 0):
        envelope = np.sin(np.pi * t / duration)[:, None] ** 2
        position = position + envelope * _band_limited(rng, len(t), dt, tremor_m)
        wobble = envelope * _band_limited(rng, len(t), dt, np.radians(tremor_deg))
        orientation = orientation * Rotation.from_rotvec(wobble)
    opening = _gripper_profile(t / duration, duration, gripper, gripper_switch)
    return Trajectory(t, position, orientation.as_quat(), opening)


def _chord_length_knots(points: list[np.ndarray]) -> np.ndarray:
    """Spline knots in [0, 1] proportional to cumulative distance (avoids overshoot on uneven spacing)."""
    gaps = np.linalg.norm(np.diff(np.array(points), axis=0), axis=1)
    gaps = np.maximum(gaps, 1e-3)  # coincident positions (pure rotations) still get their own knot
    knots = np.concatenate([[0.0], np.cumsum(gaps)])
    return knots / knots[-1]


def _band_limited(rng: np.random.Generator, n: int, dt: float, sigma: float, cutoff_hz: float = 3.0) -> np.ndarray:
    """(n, 3) Gaussian noise low-passed at about ``cutoff_hz`` and rescaled to standard deviation ``sigma``."""
    if sigma <= 0:
        return np.zeros((n, 3))
    noise = gaussian_filter1d(rng.standard_normal((n, 3)), 1.0 / (2 * np.pi * cutoff_hz * dt), axis=0)
    return noise / max(noise.std(), 1e-12) * sigma


def _gripper_profile(phase, duration, gripper, switch) -> np.ndarray:
    before, after = gripper
    if switch is None:
        return np.full_like(phase, before)
    ramp = np.clip((phase - switch) * duration / 0.5, 0.0, 1.0)
    return before + (after - before) * minimum_jerk(ramp)
