"""The training data of GCBC: (state, goal) -> one-step delta pairs drawn from the demonstrations.

Every demonstration, a (K, 6) state path, gives the study's pairs (s_t, g, s_t+1 - s_t) with g its last state
(:func:`training_pairs`). Three augmentations make a policy that generalises (see :mod:`skilldsl.encoders.gcbc`):

* :func:`arc_length_path` resamples a demonstration at equal steps along its path: a policy of the state
  alone cannot wait, and taught the holds of the demonstrations (a stop above the goal, a hold while the
  gripper closes) and their slow stretches it learns fixed points short of the goal; the timing comes back
  from :mod:`skilldsl.encoders.gcbc_timing`;
* :func:`hindsight_pairs` relabels goals: any later state on a demonstration is a goal the earlier states
  reached, which is what goal-conditioned behavioural cloning learns from;
* :func:`corrective_pairs` adds perturbed copies of the states whose targets pull back towards the
  demonstrated state (as in DART, Laskey et al. 2017), so the rollout returns to the demonstrated flow.
"""

from __future__ import annotations

import numpy as np

from skilldsl.encoders.gcbc_timing import pose_distance


def arc_length_path(state: np.ndarray, step: float) -> np.ndarray:
    """The (K, 6) state path resampled at equal path lengths ``step`` (:func:`pose_distance`), its last state
    kept: the demonstrated path without its timing, holds and slow stretches included."""
    length = np.concatenate([[0.0], np.cumsum(pose_distance(np.diff(state, axis=0)))])
    if length[-1] <= 0:
        return state[-1:].copy()
    keep = np.concatenate([[True], np.diff(length) > 0])        # arc length strictly increasing
    at = np.append(np.arange(0.0, length[-1], step), length[-1])
    if len(at) > 2 and length[-1] - at[-2] < 0.5 * step:         # no sliver of a last step
        at = np.delete(at, -2)
    return np.column_stack([np.interp(at, length[keep], state[keep, k]) for k in range(state.shape[1])])


def training_pairs(states: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """Stack (state, goal) inputs (M, 12) and one-step deltas (M, 6) of every demonstration (goal = last state)."""
    inputs, outputs = [], []
    for state in states:
        goal = np.broadcast_to(state[-1], state[:-1].shape)
        inputs.append(np.hstack([state[:-1], goal]))
        outputs.append(np.diff(state, axis=0))
    return np.vstack(inputs), np.vstack(outputs)


def hindsight_pairs(states: list[np.ndarray], goals_per_demo: int, min_fraction: float,
                    rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Pairs (s_t, s_k, s_t+1 - s_t), t < k, for ``goals_per_demo`` relabelled goals s_k per demonstration,
    k drawn uniformly from the states at least ``min_fraction`` of the way along it. Empty (0, 12) and
    (0, 6) arrays when ``goals_per_demo`` is 0."""
    inputs, outputs = [np.empty((0, 12))], [np.empty((0, 6))]
    for state in states:
        if len(state) < 2:
            continue
        first = min(len(state) - 1, max(1, int(np.ceil(min_fraction * (len(state) - 1)))))
        for k in rng.integers(first, len(state), goals_per_demo):
            inputs.append(np.hstack([state[:k], np.broadcast_to(state[k], (k, 6))]))
            outputs.append(np.diff(state[:k + 1], axis=0))
    return np.vstack(inputs), np.vstack(outputs)


def corrective_pairs(inputs: np.ndarray, outputs: np.ndarray, scales, copies: int, gain: float,
                     rotation_per_m: float, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """The training pairs plus ``copies`` perturbed copies per noise scale.

    A copy moves the state part of each input (M, 12) by e ~ N(0, scale^2) per position coordinate and
    N(0, (rotation_per_m scale)^2) per rotation-vector coordinate, and its target is delta - gain e.
    """
    all_inputs, all_outputs = [inputs], [outputs]
    per_column = np.array([1.0, 1.0, 1.0, rotation_per_m, rotation_per_m, rotation_per_m])
    for scale in scales:
        for _ in range(copies):
            noise = rng.normal(0.0, 1.0, (len(inputs), 6)) * (float(scale) * per_column)
            perturbed = inputs.copy()
            perturbed[:, :6] += noise
            all_inputs.append(perturbed)
            all_outputs.append(outputs - gain * noise)
    return np.vstack(all_inputs), np.vstack(all_outputs)
