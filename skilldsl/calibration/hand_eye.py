"""Hand-eye calibration: where the wrist camera sits on the TCP, from TCP poses and board poses.

With the camera rigidly on the TCP and the board fixed in the cell, every view i satisfies
``tcp_i * mount * board_in_camera_i = board_in_base`` (constant). :func:`calibrate_hand_eye` solves it for
``mount`` (the camera frame in the TCP frame, the robot file's ``camera.mount``) with OpenCV's
``calibrateHandEye`` (Tsai-Lenz, Park-Martin, Horaud, Andreff or Daniilidis) and reports how consistent the
views are with the answer: the spread of the board poses it implies, the residual a user can judge.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import cv2
import numpy as np
from scipy.spatial.transform import Rotation

from skilldsl.errors import UserError
from skilldsl.geometry import Pose

#: ``--method`` names and OpenCV's flags
METHODS = {"tsai": cv2.CALIB_HAND_EYE_TSAI, "park": cv2.CALIB_HAND_EYE_PARK, "horaud": cv2.CALIB_HAND_EYE_HORAUD,
           "andreff": cv2.CALIB_HAND_EYE_ANDREFF, "daniilidis": cv2.CALIB_HAND_EYE_DANIILIDIS}
#: fewer views than this get a warning
MIN_VIEWS = 8
#: the TCP should turn at least this much between some views, about at least two axes [deg]
MIN_ROTATION_DEG = 15.0


@dataclass(frozen=True)
class HandEyeCalibration:
    """The ``mount`` found, the views used, the spread of the board poses it implies (position [m], angle
    [deg]: the largest distance from their mean) and warnings about the views."""

    mount: Pose
    method: str
    views: int
    board_in_base: Pose
    spread_m: float
    spread_deg: float
    warnings: list[str] = field(default_factory=list)


def calibrate_hand_eye(tcp_poses: list[Pose], board_in_camera: list[Pose], method: str = "tsai"
                       ) -> HandEyeCalibration:
    """The camera mount from ``tcp_poses`` (TCP in the base frame) and the board's pose in the camera frame
    in the same views. Raises :class:`UserError` with fewer than 3 views or an unknown ``method``."""
    if method not in METHODS:
        raise UserError(f"--method {method!r}: one of {', '.join(METHODS)}")
    if len(tcp_poses) != len(board_in_camera):
        raise ValueError("one board pose per TCP pose")
    if len(tcp_poses) < 3:
        raise UserError(f"{len(tcp_poses)} views with the board found; hand-eye calibration needs at least 3 and "
                        f"should have {MIN_VIEWS} or more")
    rotation, translation = cv2.calibrateHandEye(
        [pose.rotation.as_matrix() for pose in tcp_poses], [pose.position.reshape(3, 1) for pose in tcp_poses],
        [pose.rotation.as_matrix() for pose in board_in_camera],
        [pose.position.reshape(3, 1) for pose in board_in_camera], method=METHODS[method])
    mount = Pose(np.ravel(translation), Rotation.from_matrix(rotation).as_quat())
    boards = [tcp * mount * board for tcp, board in zip(tcp_poses, board_in_camera, strict=True)]
    mean, spread_m, spread_deg = _spread(boards)
    return HandEyeCalibration(mount, method, len(tcp_poses), mean, spread_m, spread_deg,
                              _warnings(tcp_poses, spread_m, spread_deg))


def _spread(poses: list[Pose]) -> tuple[Pose, float, float]:
    positions = np.array([pose.position for pose in poses])
    rotations = Rotation.from_quat(np.array([pose.quaternion for pose in poses]))
    mean = Pose(positions.mean(axis=0), rotations.mean().as_quat())
    spread_m = float(np.max(np.linalg.norm(positions - mean.position, axis=1)))
    spread_deg = float(np.degrees(np.max((rotations * mean.rotation.inv()).magnitude())))
    return mean, spread_m, spread_deg


def _warnings(tcp_poses: list[Pose], spread_m: float, spread_deg: float) -> list[str]:
    warnings = []
    if len(tcp_poses) < MIN_VIEWS:
        warnings.append(f"only {len(tcp_poses)} views: take at least {MIN_VIEWS}")
    relative = [(tcp_poses[0].rotation.inv() * pose.rotation).as_rotvec() for pose in tcp_poses[1:]]
    turns = np.array([r for r in relative if np.degrees(np.linalg.norm(r)) >= MIN_ROTATION_DEG])
    if len(turns) < 2 or np.linalg.svd(turns / np.linalg.norm(turns, axis=1, keepdims=True),
                                       compute_uv=False)[1] < 0.3:
        warnings.append(f"the TCP does not turn enough between views (by {MIN_ROTATION_DEG:.0f} deg or more about "
                        "at least two different axes): the mount is poorly determined")
    if spread_m > 0.005 or spread_deg > 1.0:
        warnings.append(f"the views disagree: with this mount the board appears within {spread_m * 1000:.1f} mm / "
                        f"{spread_deg:.2f} deg of its mean pose (expect about 1 mm / 0.3 deg); check the camera "
                        "file and that the board and camera did not move")
    return warnings
