"""Where the held container sits between the fingers, from the wrist camera's depth image of its walls.

A container grasped on its axis hangs with that axis through the tool centre point (the TCP lies between the
finger pads). One caught off its centre (moved while the fingers closed on it) hangs with its axis beside the
TCP, along the pads: the fingers close it firmly, so :func:`~skilldsl.perception.held_tilt.held_tilt_deg`
sees nothing wrong, but an aligned hand then pours beside the box.

The axis is found as for the tilt (:mod:`skilldsl.perception.held_tilt`): its direction from the walls'
surface normals. Every wall normal of a cylinder (or of the flat slabs of the simulated cups) points to or
from the axis, so in the plane across the axis each wall pixel's normal is a line through it: the axis point
is the least-squares intersection of those lines, refined by dropping the lines farthest from it. The inside
and the outside of the wall both count (their normals point in and out along the same lines), and no radius
needs to be known.

The offset is the vector from the TCP to that axis, across the axis: its length says how far off its centre
the container hangs, its direction where (a put-down that subtracts it sets the container down where the TCP
would have put a centred one).
"""

from __future__ import annotations

import numpy as np

from skilldsl.geometry import Pose
from skilldsl.perception.held_tilt import (
    MIN_WALL_PIXELS,
    PARALLEL_COS,
    NoContainerInView,
    axis_from_normals,
    container_mask,
    surface_points,
)
from skilldsl.robot.base import CameraFrame

#: the share of wall lines kept in each refinement (the others lie farthest from the axis estimate)
KEEP_FRACTION = 0.8
#: refinements of the axis point
ROUNDS = 3


def axis_point(points: np.ndarray, normals: np.ndarray, axis: np.ndarray) -> np.ndarray:
    """A point (3,) of the axis of direction ``axis`` through which the wall normals at ``points`` pass:
    the least-squares intersection, across the axis, of the lines ``points + t normals``."""
    across = np.eye(3) - np.outer(axis, axis)
    where = points @ across
    lines = normals @ across
    lengths = np.linalg.norm(lines, axis=1)
    keep = lengths > 0.5          # a normal across the axis: a wall's
    where, lines = where[keep], lines[keep] / lengths[keep, None]
    if len(where) < MIN_WALL_PIXELS:
        raise NoContainerInView(f"{len(where)} wall pixels of a held container seen")
    chosen = np.ones(len(where), dtype=bool)
    for _ in range(ROUNDS):
        point = _intersection(where[chosen], lines[chosen], axis)
        offsets = where - point
        miss = np.linalg.norm(offsets - np.sum(offsets * lines, axis=1)[:, None] * lines, axis=1)
        chosen = miss <= np.quantile(miss, KEEP_FRACTION)
    return _intersection(where[chosen], lines[chosen], axis)


def _intersection(points: np.ndarray, directions: np.ndarray, axis: np.ndarray) -> np.ndarray:
    """The point nearest (least squares) to the lines ``points + t directions``, pinned along ``axis`` at the
    points' mean (the lines are all across the axis: their intersection is a line along it)."""
    count = len(points)
    # sum over the lines of (I - d d^T) and of (I - d d^T) p, without the (N, 3, 3) stack
    matrix = count * np.eye(3) - directions.T @ directions + count * np.outer(axis, axis)
    target = points.sum(axis=0) - directions.T @ np.sum(directions * points, axis=1)
    target += count * axis * (points.mean(axis=0) @ axis)
    return np.linalg.solve(matrix, target)


def held_offset(frame: CameraFrame, tcp: Pose) -> np.ndarray:
    """The vector (3,) [m, base frame] from the TCP ``tcp`` to the held container's axis, across the axis, in
    one wrist image (raises :class:`NoContainerInView` when the image shows too little of it)."""
    points, normals = surface_points(frame, container_mask(frame))
    axis = axis_from_normals(normals)
    walls = np.abs(normals @ axis) < PARALLEL_COS
    towards = axis_point(points[walls], normals[walls], axis) - tcp.position
    return towards - (towards @ axis) * axis
