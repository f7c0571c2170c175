"""The wrist camera model: matrices, projection of known points, depth linearisation, hand-eye, noise."""

from __future__ import annotations

import numpy as np
import pybullet as p
import pytest
from scipy.spatial.transform import Rotation

from skilldsl.geometry import Pose
from skilldsl.sim.camera import (
    WristCamera,
    intrinsics_from_fov,
    linearize_depth,
    project_points,
    projection_matrix,
    view_matrix,
)

DOWN = Rotation.from_euler("x", 180, degrees=True)


@pytest.fixture(scope="module")
def empty_world():
    client = p.connect(p.DIRECT)
    yield client
    p.disconnect(client)


def test_projection_matrix_matches_pybullet():
    ours = projection_matrix(640, 480, 42.0, 0.02, 3.0)
    theirs = np.array(p.computeProjectionMatrixFOV(42.0, 640 / 480, 0.02, 3.0)).reshape(4, 4, order="F")
    np.testing.assert_allclose(ours, theirs, rtol=1e-6, atol=1e-9)


def test_view_matrix_matches_pybullet_look_at():
    pose = Pose([0.3, -0.2, 0.6], (Rotation.from_euler("z", 30, degrees=True) * DOWN
                                   * Rotation.from_euler("x", 20, degrees=True)).as_quat())
    forward = pose.rotation.apply([0, 0, 1])
    up = -pose.rotation.apply([0, 1, 0])  # OpenCV y is down
    theirs = np.array(p.computeViewMatrix(pose.position, pose.position + forward, up)).reshape(4, 4, order="F")
    np.testing.assert_allclose(view_matrix(pose), theirs, atol=1e-6)


def test_intrinsics_from_vertical_fov():
    K = intrinsics_from_fov(640, 480, 90.0)
    assert K[0, 0] == pytest.approx(240.0) and K[1, 1] == pytest.approx(240.0)
    assert (K[0, 2], K[1, 2]) == pytest.approx((319.5, 239.5))
    # A point on the top edge of the vertical field of view lands on the top image border.
    top = project_points(np.array([0.0, -np.tan(np.radians(45.0)), 1.0]), K)[0]
    assert top[1] == pytest.approx(-0.5)


def test_linearize_depth_inverts_the_opengl_depth_buffer():
    near, far = 0.02, 3.0
    proj = projection_matrix(640, 480, 42.0, near, far)
    z = np.array([0.05, 0.3, 0.45, 1.0, 2.9])
    clip = proj @ np.vstack([np.zeros((2, len(z))), -z, np.ones(len(z))])
    zbuffer = 0.5 * (clip[2] / clip[3]) + 0.5
    np.testing.assert_allclose(linearize_depth(zbuffer, near, far), z, rtol=1e-9)


def test_rendered_squares_land_where_the_pinhole_model_projects_them(empty_world):
    """Mask centroids of rendered squares at random known positions vs. their projections through K."""
    client = empty_world
    vis = p.createVisualShape(p.GEOM_BOX, halfExtents=[0.02, 0.02, 0.001], physicsClientId=client)
    body = p.createMultiBody(0, -1, vis, physicsClientId=client)
    rng = np.random.default_rng(1)
    camera_pose = Pose([0.0, 0.0, 0.5], DOWN.as_quat())
    for width, height in [(640, 480), (320, 240)]:
        cam = WristCamera(client, width, height)
        offsets = []
        for _ in range(16):
            xy = rng.uniform(-0.1, 0.1, 2)
            p.resetBasePositionAndOrientation(body, [xy[0], xy[1], 0.0], [0, 0, 0, 1], physicsClientId=client)
            frame = cam.render(camera_pose)
            v, u = np.nonzero(frame.depth < 0.6)
            centre = camera_pose.inverse().position + camera_pose.inverse().rotation.apply([xy[0], xy[1], 0.001])
            offsets.append(np.array([u.mean(), v.mean()]) - project_points(centre, cam.intrinsics)[0])
        offsets = np.array(offsets)
        # Each centroid is quantised (+-0.5 px); the mean over random positions must be unbiased.
        assert np.all(np.abs(offsets) < 0.8), offsets
        assert np.all(np.abs(offsets.mean(axis=0)) < 0.15), offsets.mean(axis=0)
    p.removeBody(body, physicsClientId=client)


def test_depth_of_a_known_plane(empty_world):
    """A tilted camera over the z = 0 plane: every pixel's depth equals the analytic ray/plane z-depth."""
    client = empty_world
    vis = p.createVisualShape(p.GEOM_BOX, halfExtents=[2.0, 2.0, 0.001], physicsClientId=client)
    body = p.createMultiBody(0, -1, vis, basePosition=[0, 0, -0.001], physicsClientId=client)
    cam = WristCamera(client, 320, 240)
    pose = Pose([0.05, -0.02, 0.42], (DOWN * Rotation.from_euler("x", 25, degrees=True)).as_quat())
    frame = cam.render(pose)
    v, u = np.mgrid[0:240, 0:320]
    rays = np.stack([u, v, np.ones_like(u)], axis=-1) @ np.linalg.inv(cam.intrinsics).T  # z = 1 in camera
    rays_world = rays @ pose.rotation.as_matrix().T
    expected = -pose.position[2] / rays_world[..., 2]  # the camera z-depth at which the ray meets z = 0
    np.testing.assert_allclose(frame.depth, expected, rtol=2e-3, atol=3e-4)
    straight = cam.render(Pose([0.0, 0.0, 0.37], DOWN.as_quat()))
    np.testing.assert_allclose(straight.depth, 0.37, atol=1e-4)
    p.removeBody(body, physicsClientId=client)


def test_nothing_in_view_reads_far_and_black(empty_world):
    cam = WristCamera(empty_world, 64, 48, far=2.0)
    frame = cam.render(Pose([0.0, 0.0, 10.0]))
    assert frame.rgb.dtype == np.uint8 and frame.rgb.shape == (48, 64, 3)
    np.testing.assert_allclose(frame.depth, 2.0, rtol=1e-6)


def test_capture_composes_tcp_pose_hand_eye_and_base(empty_world):
    hand_eye = Pose([0.0, -0.05, -0.1], Rotation.from_euler("x", -12, degrees=True).as_quat())
    base = Pose([0.1, 0.2, 0.0], Rotation.from_euler("z", 90, degrees=True).as_quat())
    cam = WristCamera(empty_world, 64, 48, hand_eye=hand_eye, base_pose=base)
    tcp = Pose([0.3, 0.0, 0.4], DOWN.as_quat())
    frame = cam.capture(tcp, time=1.5)
    expected = tcp * hand_eye
    assert frame.camera_pose.distance_to(expected) == pytest.approx((0.0, 0.0), abs=1e-9)
    assert frame.time == 1.5
    np.testing.assert_array_equal(frame.intrinsics, cam.intrinsics)


def test_noise_is_deterministic_per_seed(empty_world):
    pose = Pose([0.0, 0.0, 1.0], DOWN.as_quat())

    def images(seed):
        cam = WristCamera(empty_world, 32, 24, rgb_noise_std=5.0, depth_noise_std_m=0.001, seed=seed)
        return [cam.render(pose) for _ in range(2)]

    a, b, c = images(3), images(3), images(4)
    np.testing.assert_array_equal(a[0].rgb, b[0].rgb)
    np.testing.assert_array_equal(a[1].depth, b[1].depth)
    assert not np.array_equal(a[0].rgb, a[1].rgb)
    assert not np.array_equal(a[0].depth, c[0].depth)


def test_noise_is_gaussian_noise_of_the_seed_added_to_the_clean_image(empty_world):
    pose = Pose([0.0, 0.0, 1.0], DOWN.as_quat())
    cam = WristCamera(empty_world, 32, 24, rgb_noise_std=5.0, depth_noise_std_m=0.001, seed=5)
    clean = WristCamera(empty_world, 32, 24).render(pose)
    frame = cam.render(pose)
    rng = np.random.default_rng(5)
    rgb = np.clip(np.rint(clean.rgb + 5.0 * rng.standard_normal(clean.rgb.shape, dtype=np.float32)), 0, 255)
    depth = clean.depth + 0.001 * rng.standard_normal(clean.depth.shape)
    np.testing.assert_array_equal(frame.rgb, rgb.astype(np.uint8))
    np.testing.assert_array_equal(frame.depth, np.clip(depth, cam.near, cam.far))


def test_a_burst_of_frames_is_the_same_as_successive_captures(empty_world):
    tcp = Pose([0.0, 0.0, 1.0], DOWN.as_quat())
    burst = WristCamera(empty_world, 32, 24, rgb_noise_std=5.0, depth_noise_std_m=0.001, seed=11)
    one_by_one = WristCamera(empty_world, 32, 24, rgb_noise_std=5.0, depth_noise_std_m=0.001, seed=11)
    frames = burst.capture_frames(tcp, 3, time=0.5)
    for frame, expected in zip(frames, [one_by_one.capture(tcp, time=0.5) for _ in range(3)], strict=True):
        np.testing.assert_array_equal(frame.rgb, expected.rgb)
        np.testing.assert_array_equal(frame.depth, expected.depth)
        assert frame.time == 0.5 and frame.camera_pose == expected.camera_pose
    assert not np.array_equal(frames[0].rgb, frames[1].rgb)     # each frame has its own noise


@pytest.mark.parametrize("kwargs", [dict(width=0), dict(near=0.0), dict(near=1.0, far=0.5), dict(fov_deg=0.0),
                                    dict(rgb_noise_std=-1.0)])
def test_invalid_settings_are_refused(empty_world, kwargs):
    with pytest.raises(ValueError):
        WristCamera(empty_world, **kwargs)
