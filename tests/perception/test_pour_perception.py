"""The pour's perception on rendered wrist images with known answers: particles put in the receiving box
(and none, and beside it), and a container held in front of the camera tilted by known angles and caught
known distances off its centre."""

from __future__ import annotations

import numpy as np
import pybullet as p
import pytest
from scipy.spatial.transform import Rotation

from skilldsl.geometry import Pose
from skilldsl.perception.held_offset import held_offset
from skilldsl.perception.held_tilt import NoContainerInView, held_tilt_deg
from skilldsl.perception.particles import PARTICLE_RADIUS_M, PARTICLE_RGB, particles_in_region
from skilldsl.scenes.shapes import BoxShape
from skilldsl.sim.camera import WristCamera
from skilldsl.sim.objects import make_box, make_container
from skilldsl.sim.world import World

BOX = Pose([0.45, -0.15, 0.0]).rotated([0, 0, 1], np.radians(20.0))
INNER = (BoxShape().size[0] / 2 - BoxShape().wall, BoxShape().size[1] / 2 - BoxShape().wall)
#: a camera 40 cm above the box, looking down, a little to its side
ABOVE_BOX = Pose(BOX.position + [-0.04, 0.02, 0.40], [1.0, 0.0, 0.0, 0.0])
#: the held cup in the camera frame, as the wrist camera of the cell sees it (cup bottom 20 cm ahead,
#: 4 cm to the side), upright in the base frame when the camera is ``HAND_CAMERA``
HAND_CAMERA = Pose([0.37, 0.075, 0.66], [0.7042, 0.7046, -0.0635, 0.0598])
CUP_IN_CAMERA = Pose([-0.0405, 0.0007, 0.1999], [-0.9958, -0.0044, 0.0913, 0.0004])


@pytest.fixture
def world():
    world = World()
    yield world
    world.close()


def _particles(world: World, positions) -> None:
    shape = p.createVisualShape(p.GEOM_SPHERE, radius=PARTICLE_RADIUS_M, rgbaColor=(*PARTICLE_RGB, 1.0),
                                physicsClientId=world.client)
    for position in positions:
        p.createMultiBody(0.0, -1, shape, list(position), physicsClientId=world.client)


def _on_floor(count: int, centre: Pose, rng) -> list[np.ndarray]:
    """``count`` particle centres resting on the box floor, apart from each other, inside the walls."""
    chosen: list[np.ndarray] = []
    while len(chosen) < count:
        local = np.array([rng.uniform(-INNER[0] + 0.008, INNER[0] - 0.008),
                          rng.uniform(-INNER[1] + 0.008, INNER[1] - 0.008), BoxShape().wall + PARTICLE_RADIUS_M])
        world_point = centre.position + centre.rotation.apply(local)
        if all(np.linalg.norm(world_point - other) > 2.2 * PARTICLE_RADIUS_M for other in chosen):
            chosen.append(world_point)
    return chosen


def _count(world: World, camera_pose: Pose) -> float:
    frame = WristCamera(world.client, rgb_noise_std=2.0, depth_noise_std_m=0.0005).render(camera_pose)
    return particles_in_region(frame, BOX, INNER[0], INNER[1], 0.07)


@pytest.mark.parametrize("count", [6, 20])
def test_particles_put_in_the_box_are_counted(world, count):
    make_box(world, "box", BOX)
    _particles(world, _on_floor(count, BOX, np.random.default_rng(count)))
    assert _count(world, ABOVE_BOX) == pytest.approx(count, rel=0.15)


def test_an_empty_box_counts_no_particles(world):
    make_box(world, "box", BOX)
    assert _count(world, ABOVE_BOX) < 0.5


def test_particles_beside_the_box_or_above_it_do_not_count(world):
    make_box(world, "box", BOX)
    beside = [BOX.position + BOX.rotation.apply([0.0, 0.14 + 0.02 * k, PARTICLE_RADIUS_M]) for k in range(5)]
    above = [BOX.position + BOX.rotation.apply([0.02 * k, 0.0, 0.15]) for k in range(5)]  # in a held cup
    _particles(world, beside + above)
    assert _count(world, ABOVE_BOX) < 0.5


#: where the TCP is when the cup hangs centred: on its axis, 5.5 cm above its bottom (the grasp point)
TCP = Pose((HAND_CAMERA * CUP_IN_CAMERA).position + (HAND_CAMERA * CUP_IN_CAMERA).rotation.apply([0, 0, 0.055]))


def _held_cup_frame(world: World, tilt_deg: float, axis, shift=(0.0, 0.0)) -> object:
    """The hand camera's image of a cup hanging where the cell's gripper holds it, turned ``tilt_deg``
    about ``axis`` (base frame) through the grasp point 5.5 cm above its bottom, then moved by ``shift`` [m]
    (base x, y)."""
    upright = HAND_CAMERA * CUP_IN_CAMERA
    grasp = TCP.position
    turn = Rotation.from_rotvec(np.radians(tilt_deg) * np.asarray(axis, float) / np.linalg.norm(axis))
    cup = Pose(grasp + turn.apply(upright.position - grasp) + [*shift, 0.0], (turn * upright.rotation).as_quat())
    make_container(world, "cup", "cup", cup)
    return WristCamera(world.client, rgb_noise_std=2.0, depth_noise_std_m=0.0005).render(HAND_CAMERA)


@pytest.mark.parametrize("tilt, axis", [(0.0, (1, 0, 0)), (12.0, (1, 0, 0)), (35.0, (0, 1, 0)),
                                        (35.0, (1, 1, 0)), (20.0, (1, -1, 0))])
def test_the_tilt_of_a_held_cup_is_measured_from_its_walls(world, tilt, axis):
    assert held_tilt_deg(_held_cup_frame(world, tilt, axis)) == pytest.approx(tilt, abs=3.0)


@pytest.mark.parametrize("shift, tilt", [((0.0, 0.0), 0.0), ((0.0, 0.012), 0.0), ((-0.02, 0.01), 0.0),
                                         ((0.015, 0.0), 15.0)])
def test_how_far_off_its_centre_a_held_cup_hangs_is_measured_from_its_walls(world, shift, tilt):
    # from the TCP to the cup's axis, across it (a tilt about the grasp point keeps the TCP on the axis)
    frame = _held_cup_frame(world, tilt, (1, 0, 0), shift)
    offset = held_offset(frame, TCP)
    assert np.linalg.norm(offset) == pytest.approx(np.hypot(*shift), abs=1.5e-3)
    assert np.linalg.norm(offset - [*shift, 0.0]) < 3e-3     # and its direction (the axis is within 1 deg)


def test_no_held_container_no_tilt(world):
    frame = WristCamera(world.client).render(HAND_CAMERA)
    with pytest.raises(NoContainerInView):
        held_tilt_deg(frame)
    with pytest.raises(NoContainerInView):
        held_offset(frame, TCP)
