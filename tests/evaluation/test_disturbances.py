"""The task campaign's disturbances, applied by the cell: a covered camera sees nothing, a moved container moves
with its particles (and only when it is not held), the campaign's spec entries keep their published form and
read back, draws are deterministic and the disturbed scene set is built."""

import numpy as np
import pybullet as p
import pytest

from skilldsl.evaluation.campaign import Settings, Target
from skilldsl.evaluation.disturbances import (
    CONTAINER_REGION,
    MIN_BOX_DISTANCE,
    MOVE_DISTANCE_RANGE,
    declared,
    random_disturbance,
    spec_entry,
)
from skilldsl.scenes.disturbances import Move, Occlusion, Slip
from skilldsl.sim import PyBulletRobot
from skilldsl.sim.disturbances import apply_disturbances
from skilldsl.sim.scene import CONTAINER_MARKER, random_scene, study_scenarios


def _true_position(robot, body):
    return np.asarray(p.getBasePositionAndOrientation(body, physicsClientId=robot.world.client)[0])


def test_a_covered_camera_sees_no_tag_until_it_is_uncovered():
    with PyBulletRobot(study_scenarios()[0], seed=0) as robot:
        apply_disturbances(robot, [Occlusion(0.0, 0.3)])
        assert robot.observe_markers() == {}
        frame = robot.camera.capture(robot.tcp_pose(), robot.time)
        assert frame.rgb.mean() < 5.0 and np.allclose(frame.depth, robot.camera.near, atol=0.01)
        robot.advance(0.3)
        assert CONTAINER_MARKER in robot.observe_markers()


def test_a_moved_container_moves_with_its_particles_at_the_given_time():
    with PyBulletRobot(study_scenarios()[0], seed=0) as robot:
        container = robot.scene.objects["container"]
        robot.advance(0.5)                               # let the particles settle
        seen_before = robot.observe_markers()[CONTAINER_MARKER].pose.position
        before = _true_position(robot, container.body)
        particles_before = np.array([_true_position(robot, b) for b in container.particles])
        apply_disturbances(robot, [Move(1.0, "container", (0.1, -0.05))])
        robot.advance(0.4)
        np.testing.assert_allclose(_true_position(robot, container.body), before, atol=1e-3)
        robot.advance(0.6)
        np.testing.assert_allclose(_true_position(robot, container.body), before + [0.1, -0.05, 0.0], atol=2e-3)
        particles = np.array([_true_position(robot, b) for b in container.particles])
        np.testing.assert_allclose(np.median(particles - particles_before, axis=0), [0.1, -0.05, 0.0], atol=5e-3)
        seen = robot.observe_markers()[CONTAINER_MARKER].pose.position   # perception finds it at the new place
        assert np.linalg.norm(seen - seen_before) == pytest.approx(np.hypot(0.1, 0.05), abs=0.003)


def test_the_drawn_kinds_keep_their_spec_entries_and_read_back():
    move = Move(1.0, "container", (0.1, 0.0))
    assert spec_entry(move) == {"kind": "move", "at": 1.0, "duration": 0.0, "offset": [0.1, 0.0]}
    assert spec_entry(Occlusion(0.0, 1.2)) == {"kind": "occlusion", "at": 0.0, "duration": 1.2, "offset": [0.0, 0.0]}
    for disturbance in (move, Occlusion(0.0, 1.2), Slip(2.0, 25.0)):
        assert declared(spec_entry(disturbance)) == disturbance
        assert declared(disturbance.to_dict()) == disturbance
    assert Slip(2.0, 25.0).describe() == "held object turned 25 deg in the fingers at 2.0 s"


def test_random_disturbances_are_deterministic_and_keep_the_container_in_the_region():
    kinds = set()
    for seed in range(40):
        scene = random_scene(seed)
        disturbance = random_disturbance(scene, seed)
        assert disturbance == random_disturbance(scene, seed)
        assert declared(spec_entry(disturbance)) == disturbance
        kinds.add(disturbance.kind)
        if disturbance.kind == "move":
            objects = {o.name: o for o in scene.objects}
            moved = np.asarray(objects["container"].xy) + disturbance.offset
            assert MOVE_DISTANCE_RANGE[0] - 1e-3 <= np.hypot(*disturbance.offset) <= MOVE_DISTANCE_RANGE[1] + 1e-3
            assert np.all(moved >= np.asarray(CONTAINER_REGION[0]) - 1e-3)
            assert np.all(moved <= np.asarray(CONTAINER_REGION[1]) + 1e-3)
            assert np.hypot(*(moved - objects["drop_box"].xy)) >= MIN_BOX_DISTANCE - 1e-3
    assert kinds == {"occlusion", "move"}


def test_the_task_campaign_builds_the_disturbed_scene_set():
    from skilldsl.evaluation import tasks

    specs = tasks.build(Target("tasks/pour_drink.task"), Settings(("dmp",), scenes=2, disturbed=3))
    by_set = {}
    for spec in specs:
        by_set.setdefault(spec.options["scene_set"], []).append(spec)
    assert {k: len(v) for k, v in by_set.items()} == {"study": 8, "random": 4, "disturbed": 6}   # x 2 variants
    assert all(len(s.options["disturbances"]) == 1 for s in by_set["disturbed"])
    assert all(s.options["disturbances"] == [] for s in by_set["study"] + by_set["random"])
