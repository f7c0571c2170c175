"""A lens's distortion is removed before tag poses are estimated: a simulated image warped through a
known distortion gives the tags where the undistorted image does."""

from __future__ import annotations

from dataclasses import replace

import cv2
import numpy as np

from skilldsl.perception.aruco import MarkerDetector
from skilldsl.sim import PyBulletRobot
from skilldsl.sim.description import load_robot
from skilldsl.sim.robot import RobotConfig

DISTORTION = np.array([-0.28, 0.09, 0.0008, -0.0005, 0.0])     # a webcam's barrel distortion


def _distort(rgb: np.ndarray, K: np.ndarray) -> np.ndarray:
    """The image a lens with DISTORTION would have taken: each output pixel samples the ideal image where
    the undistorted ray through it lands."""
    height, width = rgb.shape[:2]
    u, v = np.meshgrid(np.arange(width, dtype=np.float32), np.arange(height, dtype=np.float32))
    ideal = cv2.undistortPoints(np.stack([u.ravel(), v.ravel()], -1).reshape(-1, 1, 2), K, DISTORTION, P=K)
    maps = ideal.reshape(height, width, 2)
    return cv2.remap(rgb, maps[..., 0], maps[..., 1], cv2.INTER_LINEAR, borderValue=(128, 128, 128))


def test_tags_in_a_distorted_image_are_found_where_the_ideal_image_puts_them():
    # a webcam's 640x480 (the cell's own 480x360 loses tag 11 to the barrel's shrinking of the border)
    config = RobotConfig.for_arm(load_robot(None), camera_width=640, camera_height=480)
    with PyBulletRobot("scenario1", seed=0, config=config) as robot:
        frame = replace(robot.camera_frame(), depth=None)
    detector = MarkerDetector()
    ideal = {d.marker_id: d for d in detector.detect(frame)}
    warped = replace(frame, rgb=_distort(frame.rgb, frame.intrinsics))
    ignored = {d.marker_id: d for d in detector.detect(replace(warped, distortion=None))}
    corrected = {d.marker_id: d for d in detector.detect(replace(warped, distortion=DISTORTION))}
    assert set(corrected) == set(ideal) == {1, 2, 11, 13}
    for marker_id, detection in corrected.items():
        # the corners come back within the warp's resampling (measured 0.6 px) ...
        assert np.abs(detection.corners - ideal[marker_id].corners).max() < 1.0, marker_id
        # ... and the poses within 2 % of the distance (measured 1.6 %: colour-only poses of 30 mm tags move
        # that much with a few tenths of a pixel of corner error, the resampling's blur)
        error = np.linalg.norm(detection.pose_base.position - ideal[marker_id].pose_base.position)
        assert error < 0.02 * np.linalg.norm(detection.pose_camera.position), (marker_id, error)
    # ignoring the distortion puts the corners of the tags near the border 10-16 px off
    assert max(np.abs(d.corners - ideal[i].corners).max() for i, d in ignored.items()) > 8.0
