"""Marker pose estimation against ground truth, blind and empty images, averaging over frames.

Errors measured when this file was written (30 mm tags, 36 viewpoints at 0.3/0.4/0.5 m, 0-45 deg off the
tag normal): at 640x480 mean 0.014 mm / 0.06 deg, max 0.06 mm / 0.2 deg without noise; with pixel noise
(4 levels) and 1 mm depth noise over 3 frames mean 0.02 mm / 0.4 deg, max 0.08 mm / 0.7 deg; at 320x240
mean 0.05 mm / 0.23 deg, max 0.19 mm / 0.7 deg (one view, 0.5 m at 45 deg, not detected). IPPE alone (no
depth): 0.9 mm / 0.36 deg mean, 3.4 mm / 1.1 deg max at 640x480; 2.9 mm mean, 14 mm max at 320x240.
The tests below assert the issue's bounds (5 mm / 3 deg) and print the errors (pytest -s).
"""

from __future__ import annotations

import numpy as np
import pytest
from perception_scene import view_pose
from scipy.spatial.transform import Rotation

from skilldsl.geometry import Pose
from skilldsl.perception import MarkerDetector
from skilldsl.perception.aruco import fit_plane, grow_quad, kabsch, square_model
from skilldsl.robot.base import CameraFrame
from skilldsl.sim.camera import WristCamera
from skilldsl.sim.markers import marker_pose_ground_truth

POSITION_TOL_M = 0.005
ANGLE_TOL_DEG = 3.0


def _errors(cell, camera, detector, handle, views, frames=1, normal_rotation=None):
    """(position [m], angle [deg]) errors of ``handle`` seen from each (distance, tilt, azimuth) view."""
    truth = marker_pose_ground_truth(cell.client, handle)
    errors, missed = [], []
    for view in views:
        pose = view_pose(truth.position, *view, normal_rotation=normal_rotation)
        seen = detector.observe([camera.render(pose) for _ in range(frames)])
        if handle.marker_id in seen:
            errors.append(seen[handle.marker_id].pose.distance_to(truth))
        else:
            missed.append(view)
    return np.array(errors).reshape(-1, 2), missed


def _report(name, errors):
    mean, worst = errors.mean(axis=0), errors.max(axis=0)
    print(f"\n{name}: {len(errors)} views, position mean {mean[0] * 1e3:.3f} mm max {worst[0] * 1e3:.3f} mm, "
          f"angle mean {mean[1]:.3f} deg max {worst[1]:.3f} deg")


WORKING_VIEWS = [(d, tilt, az) for d in (0.3, 0.4, 0.5) for tilt in (0.0, 20.0, 40.0) for az in (0.0, 130.0)]


def test_pose_error_at_working_distance_640x480(cell):
    camera = WristCamera(cell.client, 640, 480, markers=[cell.top, cell.side])
    errors, missed = _errors(cell, camera, MarkerDetector(), cell.top, WORKING_VIEWS)
    _report("640x480 top tag", errors)
    assert missed == []
    assert errors[:, 0].max() < POSITION_TOL_M and errors[:, 1].max() < ANGLE_TOL_DEG


def test_pose_error_with_noise_averaged_over_frames(cell):
    camera = WristCamera(cell.client, 640, 480, markers=[cell.top], rgb_noise_std=4.0, depth_noise_std_m=0.001,
                         seed=2)
    views = [(0.4, 0.0, 0.0), (0.35, 30.0, 200.0), (0.5, 40.0, 70.0)]
    errors, missed = _errors(cell, camera, MarkerDetector(), cell.top, views, frames=3)
    _report("640x480 noisy, 3 frames", errors)
    assert missed == []
    assert errors[:, 0].max() < POSITION_TOL_M and errors[:, 1].max() < ANGLE_TOL_DEG


def test_pose_error_at_reduced_resolution(cell):
    camera = WristCamera(cell.client, 320, 240, markers=[cell.top])
    views = [(d, tilt, az) for d in (0.3, 0.4) for tilt in (0.0, 30.0) for az in (45.0, 250.0)]
    errors, missed = _errors(cell, camera, MarkerDetector(), cell.top, views)
    _report("320x240 top tag", errors)
    assert missed == []
    assert errors[:, 0].max() < POSITION_TOL_M and errors[:, 1].max() < ANGLE_TOL_DEG


def test_vertical_tag_and_table_tag(cell):
    """A tag on a vertical face and one on the table, in a frame that is not axis-aligned."""
    camera = WristCamera(cell.client, 640, 480, markers=[cell.top, cell.side])
    side_truth = marker_pose_ground_truth(cell.client, cell.side)
    # The side face's normal is the marker z axis: rotate the "look down at +z" view onto it.
    errors, missed = _errors(cell, camera, MarkerDetector(), cell.side, [(0.35, 0.0, 0.0), (0.4, 25.0, 90.0)],
                             normal_rotation=side_truth.rotation)
    spot_errors, spot_missed = _errors(cell, camera, MarkerDetector(), cell.spot, [(0.4, 10.0, 30.0)])
    _report("side and table tags", np.vstack([errors, spot_errors]))
    assert missed == [] and spot_missed == []
    assert np.vstack([errors, spot_errors]).max(axis=0)[0] < POSITION_TOL_M
    assert np.vstack([errors, spot_errors]).max(axis=0)[1] < ANGLE_TOL_DEG


def test_poses_are_reported_in_the_robot_base_frame(cell):
    """With the base away from the world origin, estimates match base^-1 * ground truth."""
    base = Pose([0.1, -0.3, 0.02], Rotation.from_euler("z", 70, degrees=True).as_quat())
    camera = WristCamera(cell.client, 640, 480, markers=[cell.top], base_pose=base)
    truth_base = base.inverse() * marker_pose_ground_truth(cell.client, cell.top)
    # A TCP above the tag, in the base frame; the default hand-eye puts the camera beside and behind it.
    camera_pose = view_pose(truth_base.position, 0.35, 10.0, 0.0)
    tcp = camera_pose * camera.hand_eye.inverse()
    seen = MarkerDetector().observe([camera.capture(tcp, time=2.0)])
    assert 7 in seen
    position_error, angle_error = seen[7].pose.distance_to(truth_base)
    assert position_error < POSITION_TOL_M and angle_error < ANGLE_TOL_DEG
    assert seen[7].time == 2.0 and seen[7].frames == 1


def test_blind_camera_sees_no_marker(cell):
    camera = WristCamera(cell.client, 640, 480, markers=[cell.top])
    truth = marker_pose_ground_truth(cell.client, cell.top)
    frame = camera.render(view_pose(truth.position, 0.4, 0.0, 0.0))
    assert 7 in MarkerDetector().observe([frame])  # the same view with its image is seen
    blind = CameraFrame(np.zeros_like(frame.rgb), frame.depth, frame.intrinsics, frame.camera_pose)
    assert MarkerDetector().observe([blind] * 3) == {}
    assert MarkerDetector().observe([]) == {}


def test_tag_out_of_view_is_absent_not_guessed(cell):
    camera = WristCamera(cell.client, 320, 240, markers=[cell.top, cell.side])
    truth = marker_pose_ground_truth(cell.client, cell.top)
    away = view_pose(truth.position + np.array([0.0, -0.6, 0.0]), 0.4, 0.0, 0.0)
    assert MarkerDetector().observe([camera.render(away)]) == {}


def test_averaging_counts_frames_and_drops_outliers(cell):
    """Frames whose camera pose is wrong by 5 cm are outliers against the majority and are not averaged in."""
    camera = WristCamera(cell.client, 640, 480, markers=[cell.top])
    truth = marker_pose_ground_truth(cell.client, cell.top)
    frames = [camera.render(view_pose(truth.position, 0.4, tilt, 20.0 * i)) for i, tilt in enumerate((0, 10, 20, 30))]
    bad = frames[0]
    frames.append(CameraFrame(bad.rgb, bad.depth, bad.intrinsics, bad.camera_pose.translated([0.05, 0, 0], "world"),
                              time=9.0))
    seen = MarkerDetector().observe(frames)[7]
    assert seen.frames == 4 and seen.extra["outliers"] == 1 and seen.extra["frames_total"] == 5
    position_error, angle_error = seen.pose.distance_to(truth)
    assert position_error < 1e-3 and angle_error < 1.0


def test_depth_refinement_beats_ippe_alone(cell):
    """The depth plane fixes the distance that a 45 px square gives poorly on its own."""
    camera = WristCamera(cell.client, 640, 480, markers=[cell.top])
    views = [(0.4, 0.0, 0.0), (0.5, 20.0, 90.0)]
    with_depth, _ = _errors(cell, camera, MarkerDetector(), cell.top, views)
    image_only, _ = _errors(cell, camera, MarkerDetector(use_depth=False), cell.top, views)
    assert with_depth[:, 0].mean() < image_only[:, 0].mean()
    assert with_depth[:, 0].max() < 1e-3


def test_detector_settings_are_validated():
    with pytest.raises(ValueError, match="unknown ArUco dictionary"):
        MarkerDetector("DICT_7X7_NOPE")
    with pytest.raises(ValueError, match="marker_size_m"):
        MarkerDetector(marker_size_m=0.0)
    assert MarkerDetector(marker_sizes={4: 0.05}).size_of(4) == 0.05


def test_unusable_depth_falls_back_to_the_image_alone(cell):
    """Depth that sees nothing (all far) is not trusted: the IPPE pose is kept, and marked as such."""
    camera = WristCamera(cell.client, 640, 480, markers=[cell.top])
    truth = marker_pose_ground_truth(cell.client, cell.top)
    frame = camera.render(view_pose(truth.position, 0.35, 15.0, 40.0))
    far = CameraFrame(frame.rgb, np.full_like(frame.depth, camera.far), frame.intrinsics, frame.camera_pose)
    seen = MarkerDetector().observe([far])[7]
    assert seen.extra["depth_refined_frames"] == 0
    assert MarkerDetector().observe([frame])[7].extra["depth_refined_frames"] == 1
    position_error, angle_error = seen.pose.distance_to(truth)
    assert position_error < 0.03 and angle_error < 5.0


def test_grow_quad_moves_every_edge_outwards_by_the_offset():
    square = np.array([[10.0, 10.0], [30.0, 10.0], [30.0, 30.0], [10.0, 30.0]])
    np.testing.assert_allclose(grow_quad(square, 0.5), [[9.5, 9.5], [30.5, 9.5], [30.5, 30.5], [9.5, 30.5]])
    turn = Rotation.from_euler("z", 33, degrees=True).as_matrix()[:2, :2]
    rhombus = np.array([[0.0, 0.0], [20.0, 0.0], [28.0, 12.0], [8.0, 12.0]]) @ turn.T
    grown = grow_quad(rhombus, 1.0)
    for i in range(4):  # each grown edge is parallel to the original one, 1 px further from the centre
        a, b = rhombus[i], rhombus[(i + 1) % 4]
        normal = np.array([b[1] - a[1], a[0] - b[0]]) / np.linalg.norm(b - a)
        np.testing.assert_allclose(abs((grown[i] - a) @ normal), 1.0)
        np.testing.assert_allclose(abs((grown[(i + 1) % 4] - a) @ normal), 1.0)


def test_kabsch_and_plane_fit_recover_known_transforms():
    rng = np.random.default_rng(5)
    rotation = Rotation.from_rotvec([0.3, -0.5, 1.1]).as_matrix()
    model = square_model(0.03)
    R, t = kabsch(model, model @ rotation.T + [0.1, -0.2, 0.4])
    np.testing.assert_allclose(R, rotation, atol=1e-12)
    np.testing.assert_allclose(t, [0.1, -0.2, 0.4], atol=1e-12)
    normal = np.array([0.2, -0.1, 1.0]) / np.linalg.norm([0.2, -0.1, 1.0])
    basis = np.linalg.svd(normal[None])[2][1:]
    points = rng.uniform(-0.02, 0.02, (200, 2)) @ basis + [0.0, 0.0, 0.4]
    points[:10] += 0.05 * normal  # outliers (something in front of the tag)
    centroid, fitted, rms = fit_plane(points)
    assert abs(abs(fitted @ normal) - 1.0) < 1e-9 and rms < 1e-9
    assert abs((centroid - [0.0, 0.0, 0.4]) @ normal) < 1e-9
    assert fit_plane(points[:5]) is None
