"""Camera calibration from ChArUco board views: intrinsics, distortion, reprojection error, coverage.

OpenCV's shape (plain arrays in, plain arrays and an error out): :func:`calibrate_camera` takes the board views
(:class:`skilldsl.cameras.board.BoardView`) of one camera and returns a :class:`CameraCalibration`; reading
images and writing the camera file is the caller's (``skilldsl calibrate camera``).

Coverage: a calibration is only as good as its views. :func:`coverage_warnings` says so when there are fewer
than ``MIN_VIEWS`` usable views, when the board's corners cover too little of the image (the distortion
model is then extrapolated at the borders), or when the views are too alike (all nearly facing the camera:
the focal length is then confounded with the distance; or all at the same distance and place).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import cv2
import numpy as np
from scipy.spatial.transform import Rotation

from skilldsl.cameras.board import BoardSpec, BoardView
from skilldsl.cameras.model import CameraModel
from skilldsl.errors import UserError

#: fewer views than this get a warning (OpenCV's tutorials suggest 10-20)
MIN_VIEWS = 10
#: the corners of all views should cover at least this fraction of the image
MIN_IMAGE_COVERAGE = 0.5
#: at least one view should tilt the board this much from facing the camera [deg], and the tilts should
#: spread over at least two directions
MIN_TILT_DEG = 20.0
#: a view needs this many corners to be used (a pose from fewer is poorly conditioned)
MIN_CORNERS = 8


@dataclass(frozen=True)
class CameraCalibration:
    """What calibration found: the ``model``, the RMS reprojection error [px] over all corners, each view's
    RMS error, the board poses in the camera frame (rotation vectors, translations [m]) and the warnings."""

    model: CameraModel
    rms_px: float
    view_errors_px: np.ndarray
    rotations: np.ndarray
    translations: np.ndarray
    warnings: list[str] = field(default_factory=list)


def calibrate_camera(views: list[BoardView], spec: BoardSpec, image_size: tuple[int, int],
                     fix_k3: bool = True, name: str = "") -> CameraCalibration:
    """Intrinsics and distortion (k1, k2, p1, p2, k3; k3 held at 0 with ``fix_k3``, the usual choice for
    ordinary lenses and few views) of the camera that took ``views`` of the board ``spec``.

    Raises :class:`UserError` with fewer than 3 usable views (OpenCV cannot solve with fewer)."""
    usable = [view for view in views if len(view) >= MIN_CORNERS]
    if len(usable) < 3:
        raise UserError(f"{len(usable)} usable views of the board (each with >= {MIN_CORNERS} corners); "
                        f"calibration needs at least 3 and should have {MIN_VIEWS} or more")
    points = [view.points.astype(np.float32) for view in usable]
    pixels = [view.pixels.astype(np.float32).reshape(-1, 1, 2) for view in usable]
    flags = cv2.CALIB_FIX_K3 if fix_k3 else 0
    rms, K, distortion, rvecs, tvecs = cv2.calibrateCamera(points, pixels, image_size, None, None, flags=flags)
    errors = np.array([_view_error(view, K, distortion, r, t) for view, r, t in zip(usable, rvecs, tvecs,
                                                                                      strict=True)])
    rotations = np.array([np.ravel(r) for r in rvecs])
    translations = np.array([np.ravel(t) for t in tvecs])
    model = CameraModel.from_matrix(*image_size, K, np.ravel(distortion)[:5], name=name, calibration={
        "board": str(spec), "views": len(usable), "corners": int(sum(len(v) for v in usable)),
        "reprojection_error_px": round(float(rms), 4)})
    warnings = coverage_warnings(usable, rotations, translations, image_size)
    if len(usable) < len(views):
        warnings.insert(0, f"{len(views) - len(usable)} views had fewer than {MIN_CORNERS} corners and were not used")
    return CameraCalibration(model, float(rms), errors, rotations, translations, warnings)


def _view_error(view: BoardView, K, distortion, rvec, tvec) -> float:
    projected, _ = cv2.projectPoints(view.points, rvec, tvec, K, distortion)
    return float(np.sqrt(np.mean(np.sum((projected.reshape(-1, 2) - view.pixels) ** 2, axis=1))))


def coverage_warnings(views: list[BoardView], rotations: np.ndarray, translations: np.ndarray,
                      image_size: tuple[int, int]) -> list[str]:
    """What is wrong with the views' spread (empty when nothing is)."""
    warnings = []
    if len(views) < MIN_VIEWS:
        warnings.append(f"only {len(views)} views: take at least {MIN_VIEWS}, the board at different places, "
                        "distances and tilts")
    covered = image_coverage(views, image_size)
    if covered < MIN_IMAGE_COVERAGE:
        warnings.append(f"the board's corners cover {covered:.0%} of the image (want {MIN_IMAGE_COVERAGE:.0%}): "
                        "move the board into the image's corners and edges too")
    normals = Rotation.from_rotvec(rotations).apply([0.0, 0.0, 1.0])     # board z in the camera frame
    tilts = np.degrees(np.arccos(np.clip(normals[:, 2], -1.0, 1.0)))
    if tilts.max() < MIN_TILT_DEG:
        warnings.append(f"the views are too alike: the board never tilts more than {tilts.max():.0f} deg from "
                        f"facing the camera (want some at {MIN_TILT_DEG:.0f}-45 deg)")
    else:
        tilted = normals[tilts >= MIN_TILT_DEG / 2, :2]
        directions = tilted / np.linalg.norm(tilted, axis=1, keepdims=True)
        if len(directions) < 2 or np.linalg.svd(directions, compute_uv=False)[-1] < 0.3 * np.sqrt(len(directions)):
            warnings.append("the views are too alike: the board tilts about one axis only; tilt it left/right "
                            "and towards/away from the camera")
    distances = np.linalg.norm(translations, axis=1)
    if distances.max() < 1.15 * distances.min():
        warnings.append(f"the views are too alike: every view is {np.median(distances):.2f} m away; vary the "
                        "distance too")
    return warnings


def image_coverage(views: list[BoardView], image_size: tuple[int, int], grid: int = 8) -> float:
    """The fraction of a ``grid`` x ``grid`` division of the image that some view's corners fall in."""
    width, height = image_size
    cells = set()
    for view in views:
        u = np.clip((view.pixels[:, 0] / width * grid).astype(int), 0, grid - 1)
        v = np.clip((view.pixels[:, 1] / height * grid).astype(int), 0, grid - 1)
        cells.update(zip(u.tolist(), v.tolist(), strict=True))
    return len(cells) / grid**2
