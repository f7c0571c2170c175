"""Particles seen by the wrist camera inside a box-shaped region of the world (the receiving box after a pour).

The particles are small spheres of one colour (:data:`PARTICLE_RGB`, the cell's yellow). Per image: pixels of
that hue (:func:`particle_mask`) are back-projected with the depth image into the robot base frame
(``frame.camera_pose``); those inside the region count with the area they cover on a surface facing the
camera (``depth**2 / (fx * fy)`` each), and the total area over the cross-section of one particle
(``pi r**2``) gives the *visible particle count*. Particles hidden under others or behind a wall are not
counted, so the count is a lower bound of what lies there: a threshold on it is calibrated on rendered pours
(tests/perception/test_particles.py) and errs towards "too few".

The region is a box in the axes of a pose (e.g. a tag's pose moved to the box's floor centre): ``half_x``,
``half_y`` either side of the origin, from ``-floor_margin`` below it to ``height`` above it, so that
particles still in a container held above the box (further from the floor than ``height``) do not count.
"""

from __future__ import annotations

import numpy as np

from skilldsl.geometry import Pose
from skilldsl.perception.aruco import backproject_rays
from skilldsl.robot.base import CameraFrame

#: the colour of the cell's particles (RGB in [0, 1]; :class:`skilldsl.sim.objects.ParticleSpec`)
PARTICLE_RGB = (0.95, 0.8, 0.2)
#: the radius of the cell's particles [m]
PARTICLE_RADIUS_M = 0.0065
#: how far below the region's origin a seen surface still counts [m] (depth noise, the top of a particle
#: resting on the floor is above it anyway)
FLOOR_MARGIN_M = 0.01


def particle_mask(rgb: np.ndarray, colour=PARTICLE_RGB, hue_tolerance: float = 0.12,
                  min_brightness: int = 40) -> np.ndarray:
    """Pixels (H, W) bool whose chromaticity matches ``colour``: each channel over the brightest, within
    ``hue_tolerance`` of ``colour``'s, on pixels at least ``min_brightness`` bright (shading changes the
    brightness of a lit sphere, not its channel ratios)."""
    image = np.asarray(rgb, dtype=np.float32)
    brightest = image.max(axis=2)
    lit = brightest >= min_brightness
    ratios = image / np.maximum(brightest, 1.0)[:, :, None]
    target = np.asarray(colour, dtype=np.float32) / max(colour)
    return lit & np.all(np.abs(ratios - target) <= hue_tolerance, axis=2)


def seen_points(frame: CameraFrame, mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Base-frame points (N, 3) of the ``mask`` pixels with a depth, and the area [m^2] each pixel covers
    on a surface facing the camera."""
    rows, cols = np.nonzero(mask)
    depth = frame.depth[rows, cols]
    valid = np.isfinite(depth) & (depth > 0)
    rows, cols, depth = rows[valid], cols[valid], depth[valid]
    rays = backproject_rays(np.column_stack([cols, rows]).astype(float), frame.intrinsics)
    camera = frame.camera_pose
    points = camera.position + camera.rotation.apply(rays * depth[:, None])
    fx, fy = frame.intrinsics[0, 0], frame.intrinsics[1, 1]
    return points, depth**2 / (fx * fy)


def inside_region(points: np.ndarray, region: Pose, half_x: float, half_y: float, height: float,
                  floor_margin: float = FLOOR_MARGIN_M) -> np.ndarray:
    """Which ``points`` (N, 3, base frame) lie in the region box of ``region``'s axes (see the module)."""
    local = region.rotation.inv().apply(points - region.position)
    return ((np.abs(local[:, 0]) <= half_x) & (np.abs(local[:, 1]) <= half_y)
            & (local[:, 2] >= -floor_margin) & (local[:, 2] <= height))


def particles_in_region(frame: CameraFrame, region: Pose, half_x: float, half_y: float, height: float,
                        radius: float = PARTICLE_RADIUS_M, colour=PARTICLE_RGB) -> float:
    """The visible particle count inside the region in one image (see the module docstring)."""
    points, areas = seen_points(frame, particle_mask(frame.rgb, colour))
    if len(points) == 0:
        return 0.0
    inside = inside_region(points, region, half_x, half_y, height)
    return float(areas[inside].sum() / (np.pi * radius**2))

