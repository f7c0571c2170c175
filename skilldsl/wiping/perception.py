"""Finding the parts on the table in a wrist-camera image (what ``table_clear()`` looks at).

The parts are the red cubes: pixels whose red channel is bright and clearly above green and blue
(:func:`part_mask`), grouped into connected blobs of at least ``min_pixels``. Each blob's centroid is
back-projected through the pinhole model with its median depth and mapped to the base frame by the frame's
camera pose, giving the part's position on the table. Only the image is used, never the simulator's state.
"""

from __future__ import annotations

import cv2
import numpy as np

from skilldsl.robot.base import CameraFrame


def part_mask(rgb: np.ndarray) -> np.ndarray:
    """Boolean mask (H, W) of red-part pixels in an RGB image (H, W, 3) uint8."""
    rgb = rgb.astype(np.int16)
    r, g, b = rgb[..., 0], rgb[..., 1], rgb[..., 2]
    return (r > 110) & (r - g > 70) & (r - b > 70)


def detect_parts(frame: CameraFrame, min_pixels: int = 12) -> np.ndarray:
    """Positions (N, 3) [m] in the base frame of the red parts seen in ``frame``."""
    mask = part_mask(frame.rgb).astype(np.uint8)
    count, labels, stats, centroids = cv2.connectedComponentsWithStats(mask, connectivity=8)
    inverse_k = np.linalg.inv(frame.intrinsics)
    points = []
    for label in range(1, count):
        if stats[label, cv2.CC_STAT_AREA] < min_pixels:
            continue
        depth = float(np.median(frame.depth[labels == label]))
        u, v = centroids[label]
        ray = inverse_k @ np.array([u, v, 1.0])
        points.append(frame.camera_pose.as_matrix() @ np.append(ray * depth, 1.0))
    return np.array(points)[:, :3] if points else np.zeros((0, 3))
