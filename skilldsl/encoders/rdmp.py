"""The ``rdmp`` encoder: the rotation- and shape-scaling DMP of the skill-transfer paper (eqs. 6-13).

The position part follows eq. 13::

    tau v' = k (g - x) - d v + s_g L(b, c) R_g f(s)

with k = alpha_z beta_z, d = alpha_z and the forcing term f of the plain :class:`~skilldsl.encoders.dmp.DMP`
(learned without amplitude factor). For a new start x0 and goal g, with the demonstrated (mean) start x0_d
and goal g_d:

* s_g = |g - x0| / |g_d - x0_d| scales the shape with the length of the motion (eq. 7);
* R_g is the minimal rotation taking the demonstrated direction n_d = (g_d - x0_d)/|.| onto the new one
  n = (g - x0)/|.| (eq. 9: axis n_d x n, angle arccos(n_d . n));
* L(b, c) = R0^T diag(1, b, c) R0 scales the shape across the new direction (eqs. 11-12). The rows of R0
  are the shape frame: e1 = n, e3 = the unit vector perpendicular to n closest to world up (+z), e2 =
  e3 x e1; ``b`` scales the width (e2, horizontal and perpendicular to the motion) and ``c`` the height (e3).

Because s_g L R_g maps g_d - x0_d onto g - x0, the rollout for a new start and goal is exactly the
demonstrated motion x_d(t) mapped by x0 + s_g L R_g (x_d(t) - x0_d): rotated and scaled, never distorted
(the plain DMP, whose forcing acts per world axis, distorts a rotated motion). The orientation part (rotation
vectors) is a plain DMP.

Several demonstrations are averaged in the shape's own frame: each one's forcing weights are mapped back by the
inverse of s_g L R_g from the learned displacement (the demonstrations' mean direction, their mean length) onto
its own, so that a demonstration reproduces itself whatever direction it was taught in.

Degenerate cases (all deterministic):

* parallel directions: R_g = I; antiparallel: a half turn about the axis perpendicular to n_d closest to
  world up (so a horizontal motion reversed keeps its "up" up);
* demonstrated displacement shorter than ``min_span`` (e.g. a closed loop): R_g = I and s_g = 1 (no
  direction or length to compare with; the shape is reproduced as demonstrated);
* new displacement shorter than ``min_span`` while the demonstration has one: s_g = 0 and R_g = I (eq. 7 taken
  literally: the shape shrinks with the motion; the rollout stays at the start, which is also the goal);
* vertical motion (n parallel to world z): "up" is undefined, e3 is taken as the unit vector perpendicular
  to n closest to world +x; with no new direction at all, the shape frame is the world frame (x, y, z).
"""

from __future__ import annotations

import numpy as np

from skilldsl.demos import DEFAULT_DT, Trajectory
from skilldsl.encoders.base import register_encoder
from skilldsl.encoders.dmp import DMP
from skilldsl.errors import UserError

_WORLD_UP = np.array([0.0, 0.0, 1.0])
_WORLD_X = np.array([1.0, 0.0, 0.0])
#: |sin| of the angle between two unit directions below which they count as (anti)parallel
_PARALLEL_EPS = 1e-9


def perpendicular_closest_to(n: np.ndarray, preferred: np.ndarray = _WORLD_UP) -> np.ndarray:
    """Unit vector perpendicular to the unit vector ``n`` closest to ``preferred`` (world up by default;
    world +x when ``n`` is parallel to ``preferred``)."""
    for candidate in (preferred, _WORLD_X, np.array([0.0, 1.0, 0.0])):
        perp = candidate - np.dot(candidate, n) * n
        norm = np.linalg.norm(perp)
        if norm > 1e-6:
            return perp / norm
    raise ValueError(f"no perpendicular found for {n}")  # unreachable for a unit n


def minimal_rotation(n_from: np.ndarray, n_to: np.ndarray) -> np.ndarray:
    """3x3 matrix of the smallest rotation taking unit vector ``n_from`` onto unit vector ``n_to``.

    Parallel: identity. Antiparallel: a half turn about :func:`perpendicular_closest_to` ``n_from``.
    """
    from scipy.spatial.transform import Rotation

    axis = np.cross(n_from, n_to)
    sin = np.linalg.norm(axis)
    cos = float(np.dot(n_from, n_to))
    if sin < _PARALLEL_EPS:
        if cos > 0:
            return np.eye(3)
        return Rotation.from_rotvec(np.pi * perpendicular_closest_to(n_from)).as_matrix()
    return Rotation.from_rotvec(axis / sin * np.arctan2(sin, cos)).as_matrix()


def shape_frame(direction: np.ndarray | None) -> np.ndarray:
    """R0: rows e1 = ``direction`` (unit), e2 (width), e3 (height, closest to world up); the world frame
    when ``direction`` is None."""
    if direction is None:
        return np.eye(3)
    e3 = perpendicular_closest_to(direction)
    e2 = np.cross(e3, direction)
    return np.vstack([direction, e2, e3])


def shape_scaling(direction: np.ndarray | None, b: float, c: float) -> np.ndarray:
    """L(b, c) = R0^T diag(1, b, c) R0: width ``b`` and height ``c`` across ``direction``."""
    r0 = shape_frame(direction)
    return r0.T @ np.diag([1.0, b, c]) @ r0


def shape_transform(demo_start: np.ndarray, demo_goal: np.ndarray, start: np.ndarray, goal: np.ndarray,
                    b: float = 1.0, c: float = 1.0, min_span: float = 1e-3) -> np.ndarray:
    """The 3x3 matrix s_g L(b, c) R_g of eq. 13 for positions [m] (degenerate cases: module docstring)."""
    demo_span = np.linalg.norm(demo_goal - demo_start)
    span = np.linalg.norm(goal - start)
    direction = (goal - start) / span if span >= min_span else None
    if demo_span < min_span:
        scale, rotation = 1.0, np.eye(3)
    elif direction is None:
        scale, rotation = 0.0, np.eye(3)
    else:
        scale = span / demo_span
        rotation = minimal_rotation((demo_goal - demo_start) / demo_span, direction)
    return scale * shape_scaling(direction, b, c) @ rotation


@register_encoder
class RotationDMP(DMP):
    """DMP whose position shape follows the start->goal direction and length, with width/height scaling.

    ``generate(start, goal, ..., shape_scale=(b, c))``: b scales the width, c the height of the shape
    across the start->goal direction (default (1, 1)). Hyperparameters: those of :class:`DMP`, plus
    ``min_span`` [m], the start->goal distance below which a displacement counts as zero length.
    """

    name = "rdmp"

    def __init__(self, n_basis: int = 100, alpha_z: float = 25.0, beta_z: float | None = None,
                 alpha_s: float = 1.0, temporal_scaling: float = 1.0, basis_overlap: float = 0.5,
                 convergence_tol: float = 1e-4, max_duration_factor: float = 1.1, min_span: float = 1e-3,
                 dt: float = DEFAULT_DT, smoothing_s: float = 0.0):
        super().__init__(n_basis=n_basis, alpha_z=alpha_z, beta_z=beta_z, alpha_s=alpha_s,
                         temporal_scaling=temporal_scaling, basis_overlap=basis_overlap,
                         convergence_tol=convergence_tol, max_duration_factor=max_duration_factor,
                         dt=dt, smoothing_s=smoothing_s)
        self.min_span = min_span

    def _fit(self, states: list[np.ndarray], demos: list[Trajectory]) -> None:
        """Average the demonstrations' shapes in one frame: each demonstration's position weights are mapped
        back through the transform that takes the learned displacement onto its own (the inverse of what
        generation applies), then averaged. Averaged in world axes as the plain DMP does, shapes demonstrated
        along different directions cancel, and the mean displacement they are scaled by shrinks with them
        (place_release's transfers, sideways in every direction, were reproduced 0.41 m off that way)."""
        weights = self._fit_each(states, demos)
        self.start_ = np.mean([x[0] for x in states], axis=0)
        self.goal_ = np.mean([x[-1] for x in states], axis=0)
        self.goal_[:3] = self.start_[:3] + learned_displacement([x[-1, :3] - x[0, :3] for x in states], self.min_span)
        for k, x in enumerate(states):
            transform = shape_transform(self.start_[:3], self.goal_[:3], x[0, :3], x[-1, :3], min_span=self.min_span)
            if np.linalg.matrix_rank(transform) == 3:  # a demonstration without a displacement is taken as it is
                weights[k, :, :3] = weights[k, :, :3] @ np.linalg.inv(transform).T
        self.weights_ = weights.mean(axis=0)

    def _forcing_weights(self, start: np.ndarray, goal: np.ndarray, shape_scale=(1.0, 1.0)) -> np.ndarray:
        b, c = _parse_shape_scale(shape_scale)
        transform = shape_transform(self.start_[:3], self.goal_[:3], start[:3], goal[:3], b, c, self.min_span)
        weights = self.weights_.copy()
        weights[:, :3] = self.weights_[:, :3] @ transform.T
        return weights


def learned_displacement(displacements: list[np.ndarray], min_span: float) -> np.ndarray:
    """The start -> goal displacement [m] the averaged shape is learned for: the demonstrations' mean
    direction with their mean length (the first demonstration's direction when the mean one cancels out;
    zero when no demonstration has a displacement longer than ``min_span``)."""
    displacements = np.asarray(displacements, dtype=float)
    lengths = np.linalg.norm(displacements, axis=1)
    moving = lengths >= min_span
    if not moving.any():
        return np.mean(displacements, axis=0)
    mean = displacements[moving].mean(axis=0)
    direction = mean if np.linalg.norm(mean) >= min_span else displacements[np.argmax(moving)]
    return float(lengths[moving].mean()) * direction / np.linalg.norm(direction)


def _parse_shape_scale(shape_scale) -> tuple[float, float]:
    """(b, c) as two finite floats, or a UserError."""
    if isinstance(shape_scale, (str, bytes)):
        raise UserError(f"shape_scale must be a pair (b, c) of numbers, got {shape_scale!r}")
    try:
        b, c = (float(v) for v in shape_scale)
    except (TypeError, ValueError):
        raise UserError(f"shape_scale must be a pair (b, c) of numbers, got {shape_scale!r}") from None
    if not (np.isfinite(b) and np.isfinite(c)):
        raise UserError(f"shape_scale must be finite, got {shape_scale!r}")
    return b, c
