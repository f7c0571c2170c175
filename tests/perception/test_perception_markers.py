"""Tag textures and quads: the right code, the right way round, following their objects."""

from __future__ import annotations

import cv2
import numpy as np
import pybullet as p
import pytest
from perception_scene import view_pose
from scipy.spatial.transform import Rotation

from skilldsl.geometry import Pose
from skilldsl.sim.camera import WristCamera, project_points
from skilldsl.sim.markers import (
    MARKER_CELLS,
    QUIET_ZONE_CELLS,
    aruco_dictionary,
    marker_image,
    marker_pose_ground_truth,
    marker_texture_path,
)


def _detect(gray: np.ndarray) -> dict[int, np.ndarray]:
    detector = cv2.aruco.ArucoDetector(aruco_dictionary(), cv2.aruco.DetectorParameters())
    corners, ids, _ = detector.detectMarkers(gray)
    return {} if ids is None else {int(i): c.reshape(4, 2) for i, c in zip(ids.ravel(), corners, strict=True)}


@pytest.mark.parametrize("marker_id", [0, 7, 49])
def test_marker_image_decodes_to_its_id_with_a_white_quiet_zone(marker_id):
    image = marker_image(marker_id, pixels_per_cell=10)
    side = (MARKER_CELLS + 2 * QUIET_ZONE_CELLS) * 10
    assert image.shape == (side, side)
    assert np.all(image[:10] == 255) and np.all(image[:, -10:] == 255)
    assert np.all(image[10:20, 10:-10] == 0)  # the black border bit
    assert list(_detect(cv2.copyMakeBorder(image, 20, 20, 20, 20, cv2.BORDER_CONSTANT, value=255))) == [marker_id]


def test_out_of_dictionary_ids_are_refused():
    with pytest.raises(ValueError, match="outside DICT_6X6_50"):
        marker_image(50)
    with pytest.raises(ValueError, match="unknown ArUco dictionary"):
        marker_image(1, dictionary="DICT_NOPE")


def test_texture_is_written_once(tmp_path, monkeypatch):
    monkeypatch.setenv("SKILLDSL_CACHE", str(tmp_path))
    path = marker_texture_path(5)
    assert path.parent == tmp_path / "markers" and path.exists()
    stamp = path.stat().st_mtime_ns
    assert marker_texture_path(5) == path and path.stat().st_mtime_ns == stamp
    image = cv2.imread(str(path), cv2.IMREAD_GRAYSCALE)
    np.testing.assert_array_equal(image, marker_image(5))


def test_rendered_tag_corners_are_where_ground_truth_puts_them(cell):
    """The quad is drawn unmirrored, with the tag's corners at the ground-truth frame's corners."""
    cam = WristCamera(cell.client, markers=[cell.top, cell.side])
    truth = marker_pose_ground_truth(cell.client, cell.top)
    camera_pose = view_pose(truth.position, 0.35, 20.0, 60.0)
    corners = _detect(cv2.cvtColor(cam.render(camera_pose).rgb, cv2.COLOR_RGB2GRAY))
    assert 7 in corners
    h = cell.top.size_m / 2
    model = np.array([[-h, h, 0], [h, h, 0], [h, -h, 0], [-h, -h, 0]])
    in_camera = camera_pose.inverse() * truth
    expected = project_points(in_camera.rotation.apply(model) + in_camera.position, cam.intrinsics)
    # Integer-pixel corners from the default detector: within 1.5 px, and in the same order.
    assert np.max(np.linalg.norm(corners[7] - expected, axis=1)) < 1.5


def test_fixed_tag_ground_truth_is_its_world_pose(cell):
    truth = marker_pose_ground_truth(cell.client, cell.spot)
    assert truth.distance_to(Pose([0.4, 0.15, 0.02 + 0.0005])) == pytest.approx((0.0, 0.0), abs=1e-9)


def test_attached_tag_follows_its_object(cell):
    """After the box moves, ground truth moves with it and the rendered tag (after sync) is seen there."""
    start_pos, start_quat = p.getBasePositionAndOrientation(cell.box, physicsClientId=cell.client)
    moved = Pose([0.45, -0.1, start_pos[2]], Rotation.from_euler("z", -40, degrees=True).as_quat())
    p.resetBasePositionAndOrientation(cell.box, moved.position, moved.quaternion, physicsClientId=cell.client)
    try:
        truth = marker_pose_ground_truth(cell.client, cell.top)
        expected = moved * Pose([0.0, 0.0, 0.03 + 0.0005])
        assert truth.distance_to(expected) == pytest.approx((0.0, 0.0), abs=1e-9)
        cam = WristCamera(cell.client, markers=[cell.top])
        camera_pose = view_pose(truth.position, 0.3, 0.0, 0.0)
        corners = _detect(cv2.cvtColor(cam.render(camera_pose).rgb, cv2.COLOR_RGB2GRAY))
        centre = project_points((camera_pose.inverse() * truth).position, cam.intrinsics)[0]
        assert np.linalg.norm(corners[7].mean(axis=0) - centre) < 1.0
        quad_pos, _ = p.getBasePositionAndOrientation(cell.top.quad_body, physicsClientId=cell.client)
        np.testing.assert_allclose(quad_pos, truth.position, atol=1e-9)
    finally:
        p.resetBasePositionAndOrientation(cell.box, start_pos, start_quat, physicsClientId=cell.client)


def test_quads_have_no_physical_effect(cell):
    """The quad bodies have no collision shape: nothing collides with or rests on them."""
    for handle in (cell.top, cell.side, cell.spot):
        assert p.getCollisionShapeData(handle.quad_body, -1, physicsClientId=cell.client) == ()
        assert p.getDynamicsInfo(handle.quad_body, -1, physicsClientId=cell.client)[0] == 0.0
