"""The world's primitives and interventions: what experiments build and do through the simulator's API."""

import numpy as np
import pytest

from skilldsl.geometry import Pose
from skilldsl.sim.camera import FixedCamera
from skilldsl.sim.disturbances import Pull, move_object
from skilldsl.sim.world import World, WorldConfig


@pytest.fixture
def world():
    with World(WorldConfig(time_step=0.01, gravity=0.0)) as w:
        yield w


def _box(world, position, mass=1.0):
    return world.add_body(world.box_shape((0.02, 0.02, 0.02), (0.9, 0.1, 0.1, 1.0)), position, mass=mass)


def test_a_pull_has_exactly_its_force(world):
    body = _box(world, (0.3, 0.0, 0.5), mass=2.0)
    pull = Pull(world, body)
    for _ in range(50):          # 0.5 s of 6 N along +y on 2 kg, no gravity: 0.5 * 3 * 0.5**2 = 0.375 m
        pull.apply((0.0, 6.0, 0.0))
        world.step()
    pull.release()
    world.step(10)               # released: it coasts at 1.5 m/s for 0.1 s
    position, _ = world.base_pose(body)
    assert position[1] == pytest.approx(0.375 + 0.15, rel=0.03)
    assert abs(position[0] - 0.3) < 1e-6 and abs(position[2] - 0.5) < 1e-6


def test_shift_moves_bodies_and_stops_them(world):
    bodies = [_box(world, (0.3, y, 0.5)) for y in (0.0, 0.1)]
    pull = Pull(world, bodies[0])
    pull.apply((5.0, 0.0, 0.0))
    world.step()
    pull.release()
    before = [world.base_pose(b)[0] for b in bodies]
    world.shift(bodies, np.array([0.05, -0.02, 0.0]))
    world.step(20)
    for body, start in zip(bodies, before, strict=True):
        assert np.allclose(world.base_pose(body)[0], start + [0.05, -0.02, 0.0], atol=1e-9)


def test_a_weld_carries_the_child_and_a_copy_follows_the_source(world):
    parent, child = _box(world, (0.3, 0.0, 0.5)), _box(world, (0.3, 0.0, 0.45), mass=0.1)
    world.ignore_collisions(parent, child)
    world.weld(parent, -1, child, Pose([0.3, 0.0, 0.45]), 1000.0)
    pull = Pull(world, parent)
    for _ in range(30):
        pull.apply((0.0, 0.0, 4.0))
        world.step()
    lifted = world.base_pose(child)[0]
    assert lifted[2] > 0.5 and np.allclose(world.base_pose(parent)[0] - lifted, [0.0, 0.0, 0.05], atol=1e-3)
    with World(WorldConfig(gravity=0.0)) as copy:
        copies = [_box(copy, (0.0, 0.0, 0.0)), _box(copy, (0.0, 0.0, 0.0))]
        copy.copy_state_from(world)
        for original, mirrored in zip((parent, child), copies, strict=True):
            assert np.array_equal(copy.base_pose(mirrored)[0], world.base_pose(original)[0])


def test_move_object_moves_a_container_with_its_particles():
    from skilldsl.sim import PyBulletRobot, scoring

    with PyBulletRobot("scenario1", seed=0) as robot:
        before = scoring.particle_positions(robot, "container")
        pose = scoring.object_pose(robot, "container")
        assert move_object(robot, "container", (0.03, -0.04))
        assert np.allclose(scoring.particle_positions(robot, "container"), before + [0.03, -0.04, 0.0], atol=1e-9)
        assert np.allclose(scoring.object_pose(robot, "container").position, pose.position + [0.03, -0.04, 0.0])


def test_the_fixed_camera_sees_the_table():
    with World() as world:
        image = FixedCamera(world, (64, 48), eye=(1.2, -0.9, 0.9), target=(0.3, 0.0, 0.0)).render()
    assert image.shape == (48, 64, 3) and image.dtype == np.uint8
    table = np.array([0.62, 0.55, 0.45]) * 255
    centre = image[20:28, 28:36].reshape(-1, 3).mean(axis=0)
    assert np.all(np.abs(centre - table) < 60)      # lit table colour in the middle of the picture


def test_the_worlds_solver_settings_and_rolling_friction_are_its_configs():
    import pybullet as p

    from skilldsl.sim.objects import fill_particles, make_container

    for rolling in (False, True):
        with World(WorldConfig(solver_iterations=7, joint_iterations=3, rolling_friction=rolling)) as w:
            engine = p.getPhysicsEngineParameters(physicsClientId=w.client)
            assert (engine["numSolverIterations"], engine["numNonContactInnerIterations"]) == (7, 3)
            cup = make_container(w, "cup", "cup", Pose([0.4, 0.0, 0.0]))
            particle = fill_particles(w, cup, 3)[0]
            rolling_of = [p.getDynamicsInfo(b, -1, physicsClientId=w.client)[6] for b in (cup.body, particle)]
            spinning_of_cup = p.getDynamicsInfo(cup.body, -1, physicsClientId=w.client)[7]
            if rolling:
                assert rolling_of == pytest.approx([0.0005, 0.0002]) and spinning_of_cup == pytest.approx(0.003)
            else:
                assert rolling_of == [0.0, 0.0] and spinning_of_cup == 0.0


def test_a_scenes_physics_wins_over_the_robots():
    import pybullet as p

    from skilldsl.scenes.fixtures import PhysicsSpec
    from skilldsl.sim.robot import PyBulletRobot, RobotConfig
    from skilldsl.sim.scene import SceneSpec

    def engine(scene):
        with PyBulletRobot(scene, seed=0) as robot:
            parameters = p.getPhysicsEngineParameters(physicsClientId=robot.world.client)
            return parameters["numSolverIterations"], parameters["numNonContactInnerIterations"]

    defaults = RobotConfig()
    assert engine(SceneSpec("plain")) == (defaults.solver_iterations, defaults.joint_iterations)
    assert engine(SceneSpec("stiff", physics=PhysicsSpec(solver_iterations=12, joint_iterations=1))) == (12, 1)
    assert engine(SceneSpec("half", physics=PhysicsSpec(joint_iterations=2))) == (defaults.solver_iterations, 2)
