"""Recording a run: what lands in the folder, and that recording does not change what the robot does."""

import json

import cv2
import numpy as np
import pytest
from conftest import SCENE, record

import skilldsl
from skilldsl.replay import Recording, RecordingError, RunRecorder, read_trace
from skilldsl.replay.series import COLUMNS, load_series
from skilldsl.robot.kinematic import GRIPPER_SPEED, KinematicRobot
from skilldsl.sim.description import load_robot


def test_kinematic_recording_samples_at_25_hz_without_video(kinematic_recording):
    recording = Recording.load(kinematic_recording)
    trace = read_trace(recording.trace)
    series = load_series(recording.series)
    assert list(series) == list(COLUMNS)
    # every other tick of 50 Hz, from the first tick to the last
    ticks = trace.summary["ticks"]
    assert series["t"] == pytest.approx([k / 25.0 for k in range((ticks + 1) // 2)], abs=1e-9)
    # the gripper closes at GRIPPER_SPEED from the tick `gripper close` starts (0.9 s) until it is shut
    t, gripper = np.array(series["t"]), np.array(series["gripper"])
    expected = np.clip(1.0 - GRIPPER_SPEED * (t - 0.9), 0.0, 1.0)
    assert gripper == pytest.approx(expected, abs=1e-6)
    assert recording.video is None and recording.wrist == []
    assert recording.manifest["robot"] == "KinematicRobot"


def test_the_trace_outlines_the_tree_depth_first(kinematic_recording):
    outline = read_trace(Recording.load(kinematic_recording).trace).outline()
    assert [(n["node"], n["depth"]) for n in outline] == [
        ("main", 0), ("main/set phase", 1), ("main/look", 1), ("main/wait 0.6 s", 1), ("main/try", 1),
        ("main/try/timeout 0.3 s", 2), ("main/try/timeout 0.3 s/wait 1 s", 3), ("main/try/set phase", 2),
        ("main/gripper close", 1), ("main/wait 0.4 s", 1), ("main/set phase#2", 1)]
    assert outline[2]["kind"] == "action" and outline[0]["type"] == "Sequence"


def test_pybullet_recording_has_the_video_and_the_wrist_images(pybullet_recording):
    recording = Recording.load(pybullet_recording)
    trace = read_trace(recording.trace)
    duration, fps = trace.summary["duration"], recording.manifest["video"]["fps"]
    capture = cv2.VideoCapture(str(recording.video))
    frames = 0
    while capture.read()[0]:
        frames += 1
    capture.release()
    # a frame at 0, 1/fps, ... up to the last tick: the video runs at the robot's pace
    assert frames == recording.manifest["video"]["frames"] == int(np.floor(duration * fps + 1e-9)) + 1
    # one image per observation (the tree looks once), with the tags perception found in it
    looks = [e for e in trace.events if e["event"] == "status" and e["node"] == "main/look" and e["to"] == "SUCCESS"]
    assert len(recording.wrist) == len(looks) == 1
    image = cv2.imread(str(recording.folder / recording.wrist[0]["file"]))
    xarm = load_robot("xarm6")
    assert image.shape == (xarm.camera_height, xarm.camera_width, 3)   # the wrist camera's own size
    assert 2 in recording.wrist[0]["markers"]  # scenario 1's box tag, seen from the home pose
    assert recording.wrist[0]["t"] == pytest.approx(0.0)


def test_recording_does_not_change_the_run(fixture_task, tmp_path):
    from skilldsl.sim import PyBulletRobot

    def run(recorder):
        with PyBulletRobot("scenario1", seed=3) as robot:
            trace = recorder.trace_path if recorder else tmp_path / "plain.jsonl"
            result = skilldsl.run_task(fixture_task, robot=robot, trace=trace,
                                       recorder=recorder.attach if recorder else None)
            if recorder:
                recorder.close()
            # the state at the end: joints (TCP, fingers), the next draw of the F/T sensor's noise, and (ground
            # truth, read for the test) every body's pose: the particles settling in the cup diverge at once
            state = (robot.tcp_pose().position, robot.tcp_pose().quaternion, robot.gripper_opening(), robot.wrench(),
                     body_poses(robot))
            return result, trace.read_text().splitlines(), state

    plain, plain_trace, plain_state = run(None)
    recorded, recorded_trace, recorded_state = run(RunRecorder(tmp_path / "rec"))
    assert plain.succeeded and recorded.succeeded
    assert Recording.load(tmp_path / "rec").manifest["video"]["frames"] > 5
    assert recorded_trace == plain_trace
    for plain_value, recorded_value in zip(plain_state, recorded_state, strict=True):
        assert np.array_equal(plain_value, recorded_value)


def body_poses(robot):
    """Poses of every body with physics (the tags' visual-only quads left out)."""
    import pybullet as p

    client = robot.world.client
    quads = {handle.quad_body for handle in robot.scene.markers.values()}
    bodies = [p.getBodyUniqueId(i, physicsClientId=client) for i in range(p.getNumBodies(physicsClientId=client))]
    return np.array([np.concatenate(p.getBasePositionAndOrientation(b, physicsClientId=client))
                     for b in bodies if b not in quads])


def test_a_folder_with_other_files_is_refused_and_an_old_recording_replaced(fixture_task, tmp_path):
    (tmp_path / "notes.txt").write_text("mine")
    with pytest.raises(RecordingError, match="not empty"):
        RunRecorder(tmp_path)
    assert (tmp_path / "notes.txt").read_text() == "mine"
    folder = tmp_path / "rec"
    record(fixture_task, KinematicRobot(SCENE), folder)
    (folder / "series.json").write_text("stale")
    record(fixture_task, KinematicRobot(SCENE), folder)
    assert json.loads((folder / "series.json").read_text())["t"][0] == 0.0
