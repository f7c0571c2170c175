"""Objects asleep until touched (``RobotConfig.objects_sleep``, on by default): at rest they do not move to the
bit, the arm touching one wakes it, and a disturbance that moves one leaves it awake."""

import numpy as np
import pybullet as p
import pytest
from sim_helpers import above, move_to

from skilldsl.scenes.disturbances import Move
from skilldsl.sim.disturbances import apply_disturbances
from skilldsl.sim.robot import PyBulletRobot, RobotConfig
from skilldsl.sim.scene import study_scenarios


def _state(robot, bodies):
    return [p.getBasePositionAndOrientation(b, physicsClientId=robot.world.client) for b in bodies]


def _position(robot, body):
    return np.asarray(p.getBasePositionAndOrientation(body, physicsClientId=robot.world.client)[0])


def _speed_after_a_kick(robot, body):
    """Linear speed [m/s] after one step with a 1 N sideways force on ``body``."""
    p.applyExternalForce(body, -1, [1.0, 0.0, 0.0], _position(robot, body).tolist(), p.WORLD_FRAME,
                         physicsClientId=robot.world.client)
    robot.world.step()
    return float(np.linalg.norm(p.getBaseVelocity(body, physicsClientId=robot.world.client)[0]))


@pytest.fixture
def sleeping_cell():
    robot = PyBulletRobot(study_scenarios()[0], seed=0, config=RobotConfig(objects_sleep=True))
    yield robot
    robot.close()


def test_asleep_nothing_moves_to_the_bit_and_awake_the_particles_do(sleeping_cell):
    bodies = [b for item in sleeping_cell.scene.objects.values() for b in item.bodies()]
    before = _state(sleeping_cell, bodies)
    sleeping_cell.advance(1.0)
    assert _state(sleeping_cell, bodies) == before
    assert RobotConfig().objects_sleep
    with PyBulletRobot(study_scenarios()[0], seed=0, config=RobotConfig(objects_sleep=False)) as awake:
        particles = awake.scene.objects["container"].particles
        before = _state(awake, particles)
        awake.advance(1.0)
        assert _state(awake, particles) != before, "without sleep the resting particles still move a little"


def test_a_sleeping_object_ignores_a_force_until_woken(sleeping_cell):
    container = sleeping_cell.scene.objects["container"].body
    assert _speed_after_a_kick(sleeping_cell, container) == 0.0
    sleeping_cell.world.wake([container])
    assert _speed_after_a_kick(sleeping_cell, container) > 0.0


def test_the_arm_touching_an_object_wakes_it(sleeping_cell):
    container = sleeping_cell.scene.objects["container"].body
    start = _position(sleeping_cell, container)
    move_to(sleeping_cell, above(start[0], start[1] - 0.15, 0.06), 3.0)
    move_to(sleeping_cell, above(start[0], start[1] + 0.05, 0.06), 2.0)    # sweep the fingers through it
    assert np.linalg.norm(_position(sleeping_cell, container) - start) > 0.01


def test_a_moved_object_is_awake_where_it_was_put(sleeping_cell):
    container = sleeping_cell.scene.objects["container"]
    start = _position(sleeping_cell, container.body)
    apply_disturbances(sleeping_cell, [Move(0.0, "container", (0.05, 0.0))])
    sleeping_cell.advance(0.1)
    np.testing.assert_allclose(_position(sleeping_cell, container.body), start + [0.05, 0.0, 0.0], atol=2e-3)
    assert _speed_after_a_kick(sleeping_cell, container.particles[0]) > 0.0
