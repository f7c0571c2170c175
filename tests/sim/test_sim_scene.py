"""Scenes: the study's four configurations, random scenes, round trips, tags, and determinism per seed."""

import numpy as np
import pytest
from sim_helpers import above, move_to

from skilldsl.errors import UserError
from skilldsl.geometry import Pose
from skilldsl.scenes import load as scene_loading
from skilldsl.sim import markers, scoring
from skilldsl.sim.robot import PyBulletRobot
from skilldsl.sim.scene import (
    BOX_MARKER,
    CONTAINER_MARKER,
    LOOK_POSE,
    ObjectSpec,
    SceneSpec,
    default_scene,
    load_scene,
    object_from_tag,
    pour_scene,
    random_scene,
    register_default_scene,
    study_scenarios,
)


def test_four_study_scenarios_with_container_and_box_tags():
    scenarios = study_scenarios()
    assert len(scenarios) == 4 and len({s.name for s in scenarios}) == 4
    layouts = {(s.objects[0].xy, s.objects[1].xy) for s in scenarios}
    assert len(layouts) == 4
    for spec in scenarios:
        ids = spec.marker_ids()
        assert ids["container"] == CONTAINER_MARKER and ids["drop_box"] == BOX_MARKER
        assert spec.objects[0].particles >= 20


def test_random_scenes_are_deterministic_separated_and_round_trip():
    assert random_scene(5) == random_scene(5)
    assert random_scene(5) != random_scene(6)
    for seed in range(30):
        spec = random_scene(seed)
        cup, box = (np.array(o.xy) for o in spec.objects)
        assert np.linalg.norm(cup - box) >= 0.24
        assert SceneSpec.from_dict(spec.to_dict()) == spec


def test_built_scene_has_tags_where_the_spec_says():
    spec = pour_scene("t", (0.35, 0.12), (0.42, -0.15), particles=20)
    robot = PyBulletRobot(spec)
    try:
        assert set(robot.scene.markers) == set(spec.marker_ids().values())
        assert len(robot.scene.particles()) == 20
        for name in ("container", "drop_box"):
            marker_id = spec.marker_ids()[name]
            tag = markers.marker_pose_ground_truth(robot.world.client, robot.scene.markers[marker_id])
            recovered = object_from_tag(tag, robot.scene.tag_in_object[marker_id])
            distance, angle = recovered.distance_to(scoring.object_pose(robot, name))
            assert distance < 1e-6 and angle < 1e-3
            assert tag.rotation.apply([0, 0, 1])[2] > np.cos(np.radians(1.0)), "tags lie flat, face up"
    finally:
        robot.close()


def test_load_scene_accepts_names_dicts_and_files(tmp_path):
    import yaml

    assert load_scene("scenario2") == study_scenarios()[1]
    assert load_scene("random7") == random_scene(7)
    assert load_scene(None) == load_scene("empty") == SceneSpec()
    path = tmp_path / "scene.yaml"
    path.write_text(yaml.safe_dump(random_scene(3).to_dict()))
    assert load_scene(str(path)) == random_scene(3)
    with pytest.raises(UserError, match="nor is it a scene name"):
        load_scene("scenario9")


def test_default_scene_by_task_name():
    assert default_scene("pour_drink_robust") == study_scenarios()[0]
    assert default_scene("something_else") == SceneSpec()
    register_default_scene("pour_drink_r", lambda: random_scene(1))
    try:
        assert default_scene("pour_drink_robust") == random_scene(1)     # the longest prefix wins
    finally:
        scene_loading._DEFAULT_SCENES.pop("pour_drink_r")


def test_bottle_and_glass_stand_and_keep_their_particles():
    spec = SceneSpec("b", (ObjectSpec("bottle", "bottle", (0.35, 0.15), 0.0, 4, 20),
                           ObjectSpec("glass", "glass", (0.40, -0.15), 30.0, 3, 0)))
    robot = PyBulletRobot(spec)
    try:
        robot.advance(0.5)
        assert scoring.fraction_in_container(robot, "bottle") == 1.0
        for name, obj in zip(("bottle", "glass"), spec.objects, strict=True):
            pose = scoring.object_pose(robot, name)
            assert scoring.tilt_deg(pose) < 1.0
            assert np.linalg.norm(pose.position[:2] - obj.xy) < 1e-3
    finally:
        robot.close()


@pytest.mark.parametrize("scene", ["random0", "random1", "scenario3"])
def test_look_pose_sees_container_and_box_tags_within_5_mm_and_3_deg(scene):
    robot = PyBulletRobot(scene)
    try:
        assert move_to(robot, LOOK_POSE, 2.0).status.value == "succeeded"
        seen = robot.observe_markers()
        assert {CONTAINER_MARKER, BOX_MARKER} <= set(seen)
        for marker_id in (CONTAINER_MARKER, BOX_MARKER):
            truth = markers.marker_pose_ground_truth(robot.world.client, robot.scene.markers[marker_id])
            distance, angle = seen[marker_id].pose.distance_to(truth)
            assert distance < 0.005 and angle < 3.0
    finally:
        robot.close()


def test_wrist_camera_sees_the_tags_from_a_look_pose():
    robot = PyBulletRobot(study_scenarios()[2])
    try:
        assert move_to(robot, above(0.36, 0.0, 0.36), 2.0).status.value == "succeeded"
        seen = robot.observe_markers()
        assert {CONTAINER_MARKER, BOX_MARKER} <= set(seen)
        for marker_id in (CONTAINER_MARKER, BOX_MARKER):
            truth = markers.marker_pose_ground_truth(robot.world.client, robot.scene.markers[marker_id])
            distance, angle = seen[marker_id].pose.distance_to(truth)
            assert distance < 0.005 and angle < 3.0
    finally:
        robot.close()


def _episode(seed: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    robot = PyBulletRobot(pour_scene("d", (0.40, 0.10), (0.40, -0.16), particles=20), seed=seed)
    try:
        move_to(robot, above(0.40, 0.10, 0.055), 2.0)
        robot.set_gripper(0.0)
        robot.advance(1.0)
        move_to(robot, above(0.40, 0.0, 0.2), 2.0, gripper=0.0)
        particles = scoring.particle_positions(robot, "container")
        return particles, robot.arm.joint_state()[0], np.array([robot.wrench() for _ in range(3)])
    finally:
        robot.close()


def test_same_seed_same_episode_and_seeded_sensor_noise():
    first, second, other = _episode(3), _episode(3), _episode(4)
    for a, b in zip(first, second, strict=True):
        np.testing.assert_array_equal(a, b)
    # the physics does not depend on the seed for a given scene; the sensor noise does
    np.testing.assert_array_equal(first[0], other[0])
    assert not np.allclose(first[2], other[2])
    assert Pose(np.zeros(3)) == Pose(np.zeros(3))
