"""View-frustum culling of the wrist camera: links out of view are left out of the render, and the image stays
the same to the bit."""

import struct

import numpy as np
import pybullet as p
import pytest

from skilldsl.geometry import Pose
from skilldsl.sim.culling import (
    FrustumCulling,
    _distinct_rows,
    _outside,
    _shape_points,
    frustum_tangents,
    mesh_vertices,
)

TANGENTS = (0.5, 0.4)


@pytest.mark.parametrize(("points", "outside"), [
    ([[0.0, 0.0, 1.0], [0.1, 0.1, 1.2]], False),           # straight ahead
    ([[0.0, 0.0, -1.0], [0.1, 0.1, -0.5]], True),          # behind the camera
    ([[0.6, 0.0, 1.0], [0.9, 0.1, 1.0]], True),            # right of x = 0.5 z
    ([[0.4, 0.0, 1.0], [0.9, 0.1, 1.0]], False),           # across the right plane
    ([[0.0, -0.5, 1.0], [0.1, -0.45, 1.0]], True),         # above y = -0.4 z
    ([[0.0, 0.0, 4.0], [0.0, 0.0, 5.0]], True),            # beyond the far plane
    ([[-1.0, 0.0, 1.0], [1.0, 0.0, 1.0]], False),          # spans the view although both ends are out
])
def test_a_box_is_out_of_view_only_beyond_one_plane(points, outside):
    assert _outside(np.array(points), TANGENTS, 0.02, 3.0) is outside


def test_the_frustum_covers_every_pixel_with_a_margin():
    fx, cx, cy = 400.0, 239.5, 180.0
    tangent_x, tangent_y = frustum_tangents(np.array([[fx, 0, cx], [0, fx, cy], [0, 0, 1]]), 480, 360)
    assert tangent_x > 240.0 / fx and tangent_y > 180.0 / fx
    assert tangent_x == pytest.approx(242.5 / fx)


def test_distinct_rows_are_numpys_unique_rows():
    rng = np.random.default_rng(3)
    points = rng.integers(-3, 4, size=(2000, 3)).astype(float) * 0.25      # many repeats, ties in every column
    assert np.array_equal(_distinct_rows(points), np.unique(points, axis=0))
    assert np.array_equal(_distinct_rows(points[:1]), points[:1])


def test_mesh_vertices_of_binary_and_ascii_stl_and_obj(tmp_path):
    triangle = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 2.0, 3.0]], dtype="<f4")
    binary = tmp_path / "a.stl"
    binary.write_bytes(b"\0" * 80 + struct.pack("<I", 1) + np.zeros(3, "<f4").tobytes() + triangle.tobytes() + b"\0\0")
    ascii_stl = tmp_path / "b.STL"
    ascii_stl.write_text("solid t\nfacet normal 0 0 1\nouter loop\n" + "".join(
        f"vertex {x} {y} {z}\n" for x, y, z in triangle) + "endloop\nendfacet\nendsolid t\n")
    obj = tmp_path / "c.obj"
    obj.write_text("# a triangle\n" + "".join(f"v {x} {y} {z}\n" for x, y, z in triangle) + "vn 0 0 1\nf 1 2 3\n")
    for path in (binary, ascii_stl, obj):
        np.testing.assert_array_equal(mesh_vertices(str(path)), triangle)
    assert mesh_vertices(str(tmp_path / "d.dae")) is None


def test_a_shape_of_unknown_extent_is_never_culled():
    unknown = (0, 0, p.GEOM_MESH, (1.0, 1.0, 1.0), b"/nowhere/mesh.dae", (0, 0, 0), (0, 0, 0, 1), (1, 1, 1, 1))
    missing = (0, 0, p.GEOM_MESH, (1.0, 1.0, 1.0), b"/nowhere/mesh.stl", (0, 0, 0), (0, 0, 0, 1), (1, 1, 1, 1))
    assert _shape_points(unknown) is None and _shape_points(missing) is None
    box = (0, 0, p.GEOM_BOX, (0.2, 0.4, 0.6), b"", (0, 0, 0), (0, 0, 0, 1), (1, 1, 1, 1))
    np.testing.assert_allclose(_shape_points(box).max(axis=0), [0.1, 0.2, 0.3])


@pytest.fixture(scope="module")
def cell():
    from skilldsl.sim.robot import PyBulletRobot
    from skilldsl.sim.scene import study_scenarios

    robot = PyBulletRobot(study_scenarios()[0], seed=0)
    yield robot
    robot.close()


def _render_both_ways(camera, camera_pose):
    culled = camera._render_clean(camera_pose)
    culling, camera._culling = camera._culling, None
    try:
        full = camera._render_clean(camera_pose)
    finally:
        camera._culling = culling
    return culled, full


@pytest.mark.parametrize("offset", [(0.0, 0.0, 0.0), (0.05, -0.12, -0.15), (-0.08, 0.15, 0.05)])
def test_the_culled_image_is_the_full_image_to_the_bit(cell, offset):
    camera, client = cell.camera, cell.world.client
    q, position_error, _ = cell.kinematics.ik(cell.home_pose.translated(offset, frame="world"),
                                              cell.description.home_q)
    assert position_error < 1e-3
    cell.arm.reset(q)
    camera_pose = camera.camera_pose(cell.tcp_pose())
    colours = p.getVisualShapeData(cell.arm.body, physicsClientId=client)
    hidden = camera._culling.hidden(camera.base_pose * camera_pose, camera._tangents, camera.near, camera.far)
    assert len(hidden) >= 3, "the arm's upper links are behind the wrist camera"
    assert cell.arm.joints.finger_links[0] not in {link for _, link in hidden}, "the fingers are in view"
    (rgb, depth), (rgb_full, depth_full) = _render_both_ways(camera, camera_pose)
    np.testing.assert_array_equal(rgb, rgb_full)
    np.testing.assert_array_equal(depth, depth_full)
    assert p.getVisualShapeData(cell.arm.body, physicsClientId=client) == colours


def test_a_camera_looking_at_the_arm_culls_nothing_it_sees(cell):
    camera = cell.camera
    # from the table's far side, looking back at the arm's base
    looking_back = Pose([0.9, 0.0, 0.4]).rotated([0.0, 1.0, 0.0], -np.pi / 2).rotated([0.0, 0.0, 1.0], np.pi / 2)
    culling = FrustumCulling(cell.world.client, [cell.arm.body])
    hidden = culling.hidden(camera.base_pose * looking_back, camera._tangents, camera.near, camera.far)
    assert 0 not in {link for _, link in hidden}
    (rgb, depth), (rgb_full, depth_full) = _render_both_ways(camera, looking_back)
    np.testing.assert_array_equal(rgb, rgb_full)
    np.testing.assert_array_equal(depth, depth_full)


def test_a_hidden_link_gets_back_the_colour_it_had_when_the_image_was_taken(cell):
    camera, client, body = cell.camera, cell.world.client, cell.arm.body
    camera_pose = camera.camera_pose(cell.tcp_pose())
    (hidden_body, link), *_ = camera._culling.hidden(camera.base_pose * camera_pose, camera._tangents,
                                                      camera.near, camera.far)
    assert hidden_body == body
    p.changeVisualShape(body, link, rgbaColor=[0.2, 0.4, 0.6, 1.0], physicsClientId=client)
    colours = p.getVisualShapeData(body, physicsClientId=client)
    camera._render_clean(camera_pose)
    assert p.getVisualShapeData(body, physicsClientId=client) == colours
