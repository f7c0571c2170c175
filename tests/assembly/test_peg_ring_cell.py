"""The peg-in-ring cell (its scene): geometry, tare, contact and success detection from the wrench."""

from __future__ import annotations

import numpy as np
import pytest

import skilldsl
from skilldsl.assembly.geometry import RING_XY, PegRingGeometry
from skilldsl.assembly.motions import insert
from skilldsl.assembly.scene import peg_ring_scene
from skilldsl.assembly.scoring import PegInRing
from skilldsl.compiler.tree import compile_task
from skilldsl.launch.scoring import RunInfo
from skilldsl.sim import PyBulletRobot

TASK = "tasks/peg_ring.task"


@pytest.fixture(scope="module")
def params():
    return compile_task(skilldsl.load_task(TASK)).params


def _insert_from(offset_xy, params, seed=0):
    scene = peg_ring_scene(np.asarray(RING_XY) + np.asarray(offset_xy))
    with PyBulletRobot(scene, seed=seed) as robot:
        rest = robot.wrench()
        result = insert(robot, params["insert_depth"], params["insert_time"], params["h1"])
        return rest, result, PegInRing(robot, RunInfo(None, scene, None)).peg_inserted()


def test_task_heights_match_the_cell_geometry(params):
    g = PegRingGeometry()
    assert params["approach_z"] == pytest.approx(g.approach_z)
    assert params["inserted_z"] == pytest.approx(g.inserted_z)
    assert params["insert_depth"] == pytest.approx(g.insert_depth)
    assert g.ring.inner_radius * 2 == pytest.approx(0.040) and g.peg.radius * 2 == pytest.approx(0.038)


def test_centred_insertion_goes_in_and_ends_on_the_success_wrench(params):
    rest, result, inserted = _insert_from((0.0, 0.0), params)
    assert np.linalg.norm(rest[:3]) < 0.3                      # tared: the peg's weight is not a contact
    assert inserted and result.tcp.position[2] < params["inserted_z"]
    # the descent ends on the table inside the ring: a contact whose force is the success wrench f_d
    assert result.contact and np.linalg.norm(result.wrench[:3]) > params["h1"]
    assert np.linalg.norm(result.wrench[:3] - params["f_d"]) < params["h2"]


@pytest.mark.parametrize("angle_deg", [0.0, 135.0, 250.0])
def test_offset_insertion_is_a_contact_that_points_to_the_centre(params, angle_deg):
    direction = np.array([np.cos(np.radians(angle_deg)), np.sin(np.radians(angle_deg))])
    _, result, inserted = _insert_from(0.003 * direction, params, seed=int(angle_deg))
    assert result.contact and not inserted
    assert result.tcp.position[2] > params["inserted_z"]                      # stopped on the chamfer
    force = result.wrench[:3]
    assert np.linalg.norm(force) > params["h1"]
    assert np.linalg.norm(force - params["f_d"]) > params["h2"]               # not the success wrench
    lateral = force[:2]
    # the ring edge pushes the peg's cone towards the hole centre, i.e. against the offset
    assert float(lateral @ -direction) > 0.8 * np.linalg.norm(lateral)


def test_contact_height_grows_with_the_offset(params):
    heights = [_insert_from((d, 0.0), params, seed=9)[1].tcp.position[2] for d in (0.002, 0.004, 0.006)]
    assert heights[0] < heights[1] < heights[2]
    # 45 deg chamfer: about 1 mm higher per mm of offset
    np.testing.assert_allclose(np.diff(heights), 0.002, atol=0.0006)
