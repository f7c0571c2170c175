"""ArUco marker detection and pose estimation from wrist RGB-D (or colour) images.

Per frame: ``cv2.aruco.ArucoDetector`` finds the tags (sub-pixel corner refinement; a real lens's
distortion, when the frame has one, is removed from the corners), ``cv2.solvePnPGeneric`` with
``SOLVEPNP_IPPE_SQUARE`` gives the two candidate poses of each square, and the depth image refines the pose:
a plane fitted to the depth pixels inside the tag gives its distance and normal, the four refined corners
are back-projected onto that plane and a rigid fit (Kabsch) of the tag model onto them gives the pose. A tag
whose depth is unusable, or a frame without depth (a colour camera), keeps the IPPE solution that best
agrees with the image. The pose goes to the robot base frame through the frame's ``camera_pose`` (TCP pose
from forward kinematics times the hand-eye transform).

Over several frames, :meth:`MarkerDetector.observe` drops detections far from the median position, then
averages positions (mean) and orientations (``Rotation.mean``). A tag that is not seen in any frame is absent
from the result: it is "not visible", never guessed. The marker frame is OpenCV's (see
:mod:`skilldsl.sim.markers`): origin at the tag centre, z out of the printed face.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np
from scipy.spatial.transform import Rotation

from skilldsl.geometry import Pose
from skilldsl.robot.base import CameraFrame, MarkerObservation

DEFAULT_DICTIONARY = "DICT_6X6_50"
DEFAULT_MARKER_SIZE_M = 0.030


@dataclass(frozen=True)
class MarkerDetection:
    """One tag in one frame: image ``corners`` (4, 2) [px], pose in the camera and in the base frame."""

    marker_id: int
    corners: np.ndarray
    pose_camera: Pose
    pose_base: Pose
    reprojection_error_px: float
    depth_refined: bool
    time: float


def square_model(size_m: float) -> np.ndarray:
    """Corners (4, 3) of a tag of side ``size_m`` in its own frame, in ``cv2.aruco``'s order."""
    h = size_m / 2.0
    return np.array([[-h, h, 0.0], [h, h, 0.0], [h, -h, 0.0], [-h, -h, 0.0]])


def backproject_rays(pixels: np.ndarray, intrinsics: np.ndarray) -> np.ndarray:
    """Ray directions (N, 3) with unit z through pixel centres ``pixels`` (N, 2)."""
    pixels = np.atleast_2d(pixels).astype(float)
    homogeneous = np.column_stack([pixels, np.ones(len(pixels))])
    return homogeneous @ np.linalg.inv(intrinsics).T


def fit_plane(points: np.ndarray, inlier_tol_m: float = 0.002) -> tuple[np.ndarray, np.ndarray, float] | None:
    """Least-squares plane through ``points`` (N, 3) after one outlier-rejection pass.

    Returns (centroid, unit normal, RMS residual [m]) or None with fewer than 10 points.
    """
    for _ in range(2):
        if len(points) < 10:
            return None
        centroid = points.mean(axis=0)
        _, _, vt = np.linalg.svd(points - centroid, full_matrices=False)
        normal = vt[2]
        residual = (points - centroid) @ normal
        inliers = np.abs(residual) <= max(inlier_tol_m, 3.0 * np.std(residual))
        if inliers.all():
            break
        points = points[inliers]
    return centroid, normal, float(np.sqrt(np.mean(residual[inliers] ** 2)))


def grow_quad(corners: np.ndarray, offset_px: float) -> np.ndarray:
    """Corners (4, 2) of the quad whose four edge lines are moved ``offset_px`` outwards.

    Contour refinement fits the edges through the centres of the outermost dark pixels, half a pixel inside
    the true edge of the square; growing the quad by 0.5 px removes that scale bias (about 2 % of the
    distance for a 45 px tag).
    """
    centre = corners.mean(axis=0)
    edges = np.roll(corners, -1, axis=0) - corners           # edge i runs from corner i to corner i + 1
    normals = np.column_stack([edges[:, 1], -edges[:, 0]]) / np.linalg.norm(edges, axis=1, keepdims=True)
    outward = np.sign(np.einsum("ij,ij->i", normals, corners - centre))[:, None] * normals
    grown = np.empty_like(corners)
    for i in range(4):
        # Corner i joins edge i - 1 and edge i: move it so that it is offset_px from both lines.
        n = np.vstack([outward[i - 1], outward[i]])
        grown[i] = corners[i] + np.linalg.solve(n, np.full(2, offset_px))
    return grown


def undistort_pixels(pixels: np.ndarray, frame: CameraFrame) -> np.ndarray:
    """``pixels`` (N, 2) of ``frame`` moved to where an ideal pinhole camera with the frame's intrinsics would
    see them: the frame's lens distortion removed (unchanged for a frame without distortion)."""
    if frame.distortion is None or not np.any(frame.distortion):
        return pixels
    K = np.asarray(frame.intrinsics, dtype=float)
    ideal = cv2.undistortPoints(pixels.reshape(-1, 1, 2), K, np.asarray(frame.distortion, dtype=float), P=K)
    return ideal.reshape(-1, 2)


def kabsch(model: np.ndarray, measured: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rotation R and translation t minimising ||R model + t - measured|| (rows are points)."""
    model_c, measured_c = model.mean(axis=0), measured.mean(axis=0)
    u, _, vt = np.linalg.svd((model - model_c).T @ (measured - measured_c))
    d = np.sign(np.linalg.det(vt.T @ u.T))
    rotation = vt.T @ np.diag([1.0, 1.0, d]) @ u.T
    return rotation, measured_c - rotation @ model_c


class MarkerDetector:
    """Detect ArUco tags and estimate their poses in the robot base frame.

    Parameters
    ----------
    dictionary : name of an OpenCV predefined dictionary.
    marker_size_m : side of the black square [m] of every tag, unless ``marker_sizes`` says otherwise.
    marker_sizes : per-id sizes [m].
    use_depth : refine poses with the depth image (else IPPE only).
    max_reprojection_error_px : detections whose IPPE fit is worse than this are dropped.
    outlier_distance_m : across frames, detections this far from the median position are dropped.
    edge_offset_px : the detected quad is grown by this much to undo the contour fit's inward bias.
    """

    def __init__(self, dictionary: str = DEFAULT_DICTIONARY, marker_size_m: float = DEFAULT_MARKER_SIZE_M,
                 *, marker_sizes: dict[int, float] | None = None, use_depth: bool = True,
                 max_reprojection_error_px: float = 2.0, outlier_distance_m: float = 0.01,
                 edge_offset_px: float = 0.5) -> None:
        if not marker_size_m > 0:
            raise ValueError(f"marker_size_m must be positive, got {marker_size_m}")
        try:
            dict_ = cv2.aruco.getPredefinedDictionary(getattr(cv2.aruco, dictionary))
        except AttributeError:
            raise ValueError(f"unknown ArUco dictionary {dictionary!r}") from None
        self.dictionary, self.marker_size_m = dictionary, float(marker_size_m)
        self.marker_sizes = dict(marker_sizes or {})
        self.use_depth = use_depth
        self.max_reprojection_error_px = float(max_reprojection_error_px)
        self.outlier_distance_m = float(outlier_distance_m)
        self.edge_offset_px = float(edge_offset_px)
        params = cv2.aruco.DetectorParameters()
        # Contour refinement fits lines to the whole edges of the square. On 30 mm tags at 0.3-0.5 m it was
        # about 10x more accurate than SUBPIX (corner windows of 1-2 px) and than no refinement, and
        # unbiased, unlike APRILTAG (0.4 mm offset): mean 0.02 mm / 0.06 deg against 0.1 mm / 0.4 deg at
        # 640x480 on 36 viewpoints (figures in tests/perception/test_perception_aruco.py).
        params.cornerRefinementMethod = cv2.aruco.CORNER_REFINE_CONTOUR
        # Tags of 30 mm at 0.5 m are only ~40 px around in a 640x480 image: accept small perimeters.
        params.minMarkerPerimeterRate = 0.02
        self._detector = cv2.aruco.ArucoDetector(dict_, params)

    def size_of(self, marker_id: int) -> float:
        """Side [m] of tag ``marker_id``."""
        return float(self.marker_sizes.get(marker_id, self.marker_size_m))

    def detect(self, frame: CameraFrame) -> list[MarkerDetection]:
        """Every tag found in ``frame`` with a pose; ids seen twice in one frame are ambiguous and dropped."""
        rgb = np.asarray(frame.rgb)
        if rgb.size == 0 or not rgb.any():
            return []
        gray = cv2.cvtColor(rgb, cv2.COLOR_RGB2GRAY) if rgb.ndim == 3 else rgb
        corners, ids, _ = self._detector.detectMarkers(gray)
        if ids is None or len(ids) == 0:
            return []
        ids = ids.ravel().tolist()
        detections = []
        for marker_corners, marker_id in zip(corners, ids, strict=True):
            if ids.count(marker_id) > 1:
                continue
            quad = grow_quad(marker_corners.reshape(4, 2).astype(float), self.edge_offset_px)
            quad = undistort_pixels(quad, frame)
            detection = self._estimate(frame, int(marker_id), quad)
            if detection is not None:
                detections.append(detection)
        return detections

    def observe(self, frames: list[CameraFrame]) -> dict[int, MarkerObservation]:
        """Tags seen in ``frames``, each averaged over the frames that saw it, by id (base frame)."""
        by_id: dict[int, list[MarkerDetection]] = {}
        for frame in frames:
            for detection in self.detect(frame):
                by_id.setdefault(detection.marker_id, []).append(detection)
        return {marker_id: self._average(marker_id, dets, len(frames)) for marker_id, dets in by_id.items()}

    # -- one detection -------------------------------------------------------------------------------------

    def _estimate(self, frame: CameraFrame, marker_id: int, corners: np.ndarray) -> MarkerDetection | None:
        model = square_model(self.size_of(marker_id))
        K = np.asarray(frame.intrinsics, dtype=float)
        n, rvecs, tvecs, errors = cv2.solvePnPGeneric(model, corners, K, None, flags=cv2.SOLVEPNP_IPPE_SQUARE)
        if n == 0:
            return None
        candidates = [(Rotation.from_rotvec(np.ravel(r)).as_matrix(), np.ravel(t)) for r, t in zip(rvecs, tvecs,
                                                                                                     strict=True)]
        errors = np.ravel(errors)
        if errors.min() > self.max_reprojection_error_px:
            return None
        rotation, translation = candidates[int(np.argmin(errors))]
        use_depth = self.use_depth and frame.depth is not None
        refined = self._refine_with_depth(frame, corners, model, candidates) if use_depth else None
        if refined is not None:
            rotation, translation = refined
        pose_camera = Pose(translation, Rotation.from_matrix(rotation).as_quat())
        return MarkerDetection(marker_id, corners, pose_camera, frame.camera_pose * pose_camera,
                               float(errors.min()), refined is not None, float(frame.time))

    def _refine_with_depth(self, frame: CameraFrame, corners: np.ndarray, model: np.ndarray,
                           candidates: list[tuple[np.ndarray, np.ndarray]]) -> tuple[np.ndarray, np.ndarray] | None:
        """Pose from the depth plane under the tag and the corner rays, or None if depth is unusable."""
        K = np.asarray(frame.intrinsics, dtype=float)
        plane = self._depth_plane(frame, corners, K)
        if plane is None:
            return None
        centroid, normal, rms = plane
        if rms > 0.1 * (model[1, 0] - model[0, 0]):
            return None
        rays = backproject_rays(corners, K)
        denominators = rays @ normal
        if np.any(np.abs(denominators) < 1e-6):
            return None
        points = rays * ((centroid @ normal) / denominators)[:, None]
        rotation, translation = kabsch(model, points)
        # The measured square must be about the size of the model (else the depth saw something else).
        fitted = model @ rotation.T + translation
        if np.max(np.linalg.norm(fitted - points, axis=1)) > 0.15 * (model[1, 0] - model[0, 0]):
            return None
        # And its distance must agree with what the image says (IPPE), within 15 %.
        ippe_depth = min(np.linalg.norm(t) for _, t in candidates)
        if abs(np.linalg.norm(translation) - ippe_depth) > 0.15 * ippe_depth:
            return None
        return rotation, translation

    @staticmethod
    def _depth_plane(frame: CameraFrame, corners: np.ndarray, K: np.ndarray):
        """Plane fitted to the depth pixels of the inner 80 % of the tag (camera frame), or None."""
        depth = np.asarray(frame.depth, dtype=float)
        centre = corners.mean(axis=0)
        inner = centre + 0.8 * (corners - centre)
        mask = np.zeros(depth.shape, dtype=np.uint8)
        cv2.fillConvexPoly(mask, np.rint(inner).astype(np.int32), 1)
        v, u = np.nonzero(mask)
        z = depth[v, u]
        valid = np.isfinite(z) & (z > 0)
        if valid.sum() < 10:
            return None
        rays = backproject_rays(np.column_stack([u[valid], v[valid]]), K)
        return fit_plane(rays * z[valid, None])

    # -- several frames ------------------------------------------------------------------------------------

    def _average(self, marker_id: int, detections: list[MarkerDetection], n_frames: int) -> MarkerObservation:
        positions = np.array([d.pose_base.position for d in detections])
        keep = np.linalg.norm(positions - np.median(positions, axis=0), axis=1) <= self.outlier_distance_m
        if not keep.any():
            keep[:] = True
        kept = [d for d, k in zip(detections, keep, strict=True) if k]
        rotation = Rotation.from_quat(np.array([d.pose_base.quaternion for d in kept])).mean()
        pose = Pose(positions[keep].mean(axis=0), rotation.as_quat())
        extra = {
            "frames_total": n_frames,
            "position_std_m": float(np.linalg.norm(positions[keep].std(axis=0))),
            "reprojection_error_px": float(np.mean([d.reprojection_error_px for d in kept])),
            "depth_refined_frames": sum(d.depth_refined for d in kept),
            "outliers": int((~keep).sum()),
        }
        return MarkerObservation(marker_id, pose, max(d.time for d in kept), len(kept), extra)
