"""The tilt of the container held in the gripper, from the wrist camera's depth image of its walls.

The camera rides on the hand, so it always sees the held container from the same place: its rim, its
inside and the outside of one side, 10-20 cm away; the tag on the container's tab is out of the image
whatever pose the arm takes (no second observation pose can show it). The container's axis is found from
its walls instead:

1. the container's pixels: near the camera (depth below ``max_depth``), coloured (saturation above
   ``min_saturation``: the gripper's fingers are grey) and not particle-coloured (the particles inside);
2. a surface normal per pixel from the smoothed depth image (central differences ``step`` pixels apart),
   dropping pixels at depth edges;
3. the walls' normals are perpendicular to the axis and the rim's, the floor's and the tab's parallel to
   it: starting from the base z axis (an upright container), the axis is the direction least aligned with
   the normals that are not within ``PARALLEL_COS`` of it (the smallest eigenvector of their scatter),
   refined a few times.

The tilt is the angle between that axis and the base z axis (the sign of the axis does not matter).
"""

from __future__ import annotations

import cv2
import numpy as np

from skilldsl.perception.aruco import backproject_rays
from skilldsl.perception.particles import particle_mask
from skilldsl.robot.base import CameraFrame

#: a normal this close to the axis estimate (|cos|) belongs to a face across the axis (rim, floor, tab)
PARALLEL_COS = 0.6
#: fewer wall pixels than this: no estimate
MIN_WALL_PIXELS = 500


class NoContainerInView(LookupError):
    """The wrist image shows too little of a held container to measure its tilt."""


def container_mask(frame: CameraFrame, max_depth: float = 0.25, min_saturation: float = 0.2) -> np.ndarray:
    """Pixels (H, W) of a held container: near, coloured, not particles (see the module docstring)."""
    rgb = frame.rgb.astype(np.float32)
    brightest = rgb.max(axis=2)
    saturation = (brightest - rgb.min(axis=2)) / np.maximum(brightest, 1.0)
    return (frame.depth < max_depth) & (saturation > min_saturation) & ~particle_mask(frame.rgb)


def surface_normals(frame: CameraFrame, mask: np.ndarray, step: int = 4,
                    edge_m: float = 0.004) -> np.ndarray:
    """Unit normals (N, 3) in the base frame at the ``mask`` pixels away from depth edges."""
    return surface_points(frame, mask, step, edge_m)[1]


def surface_points(frame: CameraFrame, mask: np.ndarray, step: int = 4,
                   edge_m: float = 0.004) -> tuple[np.ndarray, np.ndarray]:
    """The points (N, 3) and unit normals (N, 3), base frame, at the ``mask`` pixels away from depth edges."""
    depth = cv2.blur(frame.depth.astype(np.float32), (5, 5))
    height, width = depth.shape
    cols, rows = np.meshgrid(np.arange(width, dtype=float), np.arange(height, dtype=float))
    rays = backproject_rays(np.column_stack([cols.ravel(), rows.ravel()]), frame.intrinsics)
    points = (rays * depth.reshape(-1, 1)).reshape(height, width, 3)
    du = points[:, 2 * step:] - points[:, :-2 * step]
    dv = points[2 * step:] - points[:-2 * step]
    inner = (slice(step, height - step), slice(step, width - step))
    normals = np.cross(du[inner[0]], dv[:, inner[1]])
    smooth = np.abs(frame.depth[inner] - depth[inner]) < edge_m
    keep = mask[inner] & smooth
    # a neighbour off the container (another depth) bends the difference: both ends must be on it too
    keep &= mask[:-2 * step, step:width - step] & mask[2 * step:, step:width - step]
    keep &= mask[step:height - step, :-2 * step] & mask[step:height - step, 2 * step:]
    found, where = normals[keep], points[inner][keep]
    lengths = np.linalg.norm(found, axis=1)
    found, where = found[lengths > 0] / lengths[lengths > 0, None], where[lengths > 0]
    camera = frame.camera_pose
    return camera.rotation.apply(where) + camera.position, camera.rotation.apply(found)


def axis_from_normals(normals: np.ndarray, start=(0.0, 0.0, 1.0), rounds: int = 4) -> np.ndarray:
    """The axis (unit, base frame) least aligned with the wall normals among ``normals`` (module docstring)."""
    axis = np.asarray(start, dtype=float) / np.linalg.norm(start)
    for _ in range(rounds):
        walls = normals[np.abs(normals @ axis) < PARALLEL_COS]
        if len(walls) < MIN_WALL_PIXELS:
            raise NoContainerInView(f"{len(walls)} wall pixels of a held container seen")
        _, vectors = np.linalg.eigh(walls.T @ walls)
        axis = vectors[:, 0] * np.sign(vectors[2, 0] or 1.0)
    return axis


def held_tilt_deg(frame: CameraFrame) -> float:
    """The held container's tilt from the vertical [deg] in one wrist image (raises
    :class:`NoContainerInView` when the image shows too little of it)."""
    normals = surface_normals(frame, container_mask(frame))
    axis = axis_from_normals(normals)
    return float(np.degrees(np.arccos(np.clip(abs(axis[2]), 0.0, 1.0))))
