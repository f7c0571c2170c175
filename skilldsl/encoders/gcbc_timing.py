"""The time law of a GCBC rollout: the demonstrations' progress along their paths over time.

A policy of the state alone cannot wait, so the demonstrations' holds (a stop above the goal, a hold while the
gripper closes) are left out of its training data (:func:`skilldsl.encoders.gcbc_data.moving_steps`). The
timing comes back here, as a DMP's canonical system gives its shape a timing: the rollout's path is retimed
so that its progress along the path at phase t / duration is the demonstrations' mean progress at that phase
(:func:`mean_progress_profile`, :func:`retime`). The gripper follows the same phase, as in the
demonstrations, so it closes when the path has arrived where the demonstrations had.
"""

from __future__ import annotations

import numpy as np

#: metres of path one radian of TCP rotation counts as, in path lengths and distances (a 10 cm lever)
ROTATION_LENGTH_M = 0.1
#: samples of the stored mean progress-over-time profile
PROGRESS_SAMPLES = 101


def pose_distance(offset: np.ndarray) -> np.ndarray:
    """Length of 6-D state offsets (..., 6): hypot(position [m], ROTATION_LENGTH_M x rotation vector [rad])."""
    return np.hypot(np.linalg.norm(offset[..., :3], axis=-1),
                    ROTATION_LENGTH_M * np.linalg.norm(offset[..., 3:], axis=-1))


def path_progress(state: np.ndarray) -> np.ndarray:
    """Progress along a (K, 6) state path, 0 at the start and 1 at the end (all 0 for a path that does not
    move): its cumulative step length (:func:`pose_distance`) over its length."""
    length = np.concatenate([[0.0], np.cumsum(pose_distance(np.diff(state, axis=0)))])
    return length / length[-1] if length[-1] > 0 else length


def mean_progress_profile(states: list[np.ndarray]) -> np.ndarray:
    """The demonstrations' mean progress along their paths at :data:`PROGRESS_SAMPLES` equally spaced phases
    (time / duration), non-decreasing from 0 to 1 (the identity when no demonstration moves)."""
    phases = np.linspace(0.0, 1.0, PROGRESS_SAMPLES)
    profiles = [np.interp(phases, np.linspace(0.0, 1.0, len(s)), path_progress(s)) for s in states if len(s) > 1]
    if not profiles:
        return phases
    profile = np.maximum.accumulate(np.mean(profiles, axis=0))
    return (profile - profile[0]) / (profile[-1] - profile[0]) if profile[-1] > profile[0] else phases


def sample_times(duration: float, dt: float) -> np.ndarray:
    """0, dt, 2 dt, ... and ``duration`` itself as the last sample."""
    t = np.arange(0.0, duration, dt)
    if t.size == 0 or duration - t[-1] > 1e-9:
        t = np.append(t, duration)
    return t


def retime(states: np.ndarray, profile: np.ndarray, t: np.ndarray) -> np.ndarray:
    """The (K, 6) path ``states`` at times ``t`` (0 .. duration): at phase t / duration it has advanced along
    the path as far as ``profile`` (progress at equally spaced phases) says."""
    wanted = np.interp(t / t[-1] if t[-1] > 0 else np.ones_like(t), np.linspace(0.0, 1.0, len(profile)), profile)
    moves = np.concatenate([[True], pose_distance(np.diff(states, axis=0)) > 0])
    path = states[moves]                                     # progress strictly increasing along it
    if len(path) < 2:
        return np.repeat(states[-1:], len(t), axis=0)
    progress = path_progress(path)
    return np.column_stack([np.interp(wanted, progress, path[:, k]) for k in range(path.shape[1])])
