"""Cameras as sources and ``skilldsl perceive``, tested on the files a ``run --record`` of the simulated cell
writes (wrist JPEGs, the overview MP4): the tags found in them are where the scene put them."""

from __future__ import annotations

import contextlib
import io
import json

import numpy as np
import pytest

from skilldsl.cameras.model import CameraModel, write_camera
from skilldsl.cameras.sources import ImageFolder, LiveCamera, VideoFile, open_source
from skilldsl.cli import main
from skilldsl.errors import UserError
from skilldsl.geometry import Pose
from skilldsl.scenes.kinematic import kinematic_scene
from skilldsl.scenes.load import load_scene
from skilldsl.sim.camera import TINY_RENDERER_PIXEL_OFFSET, intrinsics_from_fov
from skilldsl.sim.description import load_robot

SCENE = "tasks/scenes/scenario1.yaml"
LOOK = """task look_twice

marker drink = 1
marker box = 2

tree {
    sequence memory {
        look
        wait(0.2)
        look
    }
}
"""


@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    folder = tmp_path_factory.mktemp("rec")
    task = folder / "look.task"
    task.write_text(LOOK)
    with contextlib.redirect_stdout(io.StringIO()):
        assert main(["run", str(task), "--scene", SCENE, "--record", str(folder / "run"), "--json"]) == 0
    return folder / "run"


@pytest.fixture(scope="module")
def wrist_camera(tmp_path_factory):
    """The camera file of the simulated wrist camera (its pinhole intrinsics; a pinhole has no distortion)."""
    arm = load_robot("xarm6")
    K = intrinsics_from_fov(arm.camera_width, arm.camera_height, arm.camera_fov_deg, TINY_RENDERER_PIXEL_OFFSET)
    return write_camera(CameraModel.from_matrix(arm.camera_width, arm.camera_height, K, name="simulated wrist"),
                        tmp_path_factory.mktemp("cam") / "wrist.yaml")


def _tcp_at(series: dict, t: float) -> Pose:
    k = int(np.argmin(np.abs(np.asarray(series["t"]) - t)))
    return Pose([series[a][k] for a in "xyz"], [series[a][k] for a in ("qx", "qy", "qz", "qw")])


def _normal_error_deg(seen: Pose, true: Pose, eye: np.ndarray) -> float:
    """The angle between the seen tag's normal and the true one or its mirror about the line of sight."""
    seen_normal, true_normal = seen.as_matrix()[:3, 2], true.as_matrix()[:3, 2]
    sight = (true.position - eye) / np.linalg.norm(true.position - eye)
    mirror = 2 * np.dot(true_normal, sight) * sight - true_normal
    return min(np.degrees(np.arccos(np.clip(np.dot(seen_normal, n), -1, 1))) for n in (true_normal, mirror))


def test_a_recordings_wrist_images_show_the_tags_the_robot_saw_where_the_scene_put_them(recording, wrist_camera,
                                                                                         capsys):
    assert main(["perceive", str(recording), "--camera", str(wrist_camera), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    manifest = json.loads((recording / "recording.json").read_text())
    series = json.loads((recording / "series.json").read_text())
    truth = kinematic_scene(load_scene(SCENE, "pybullet"))["markers"]
    mount = load_robot("xarm6").camera_mount
    assert report["frame"] == "camera" and len(report["images"]) == len(manifest["wrist"]) == 2
    for observation, image in zip(manifest["wrist"], report["images"], strict=True):
        # the same tags as the robot's perception found in that observation (the recording's index)
        assert [tag["id"] for tag in image["markers"]] == observation["markers"]
        camera = _tcp_at(series, observation["t"]) * mount
        for tag in image["markers"]:
            seen = camera * Pose(tag["position"], tag["quaternion"])
            true = Pose(truth[tag["id"]]["position"], truth[tag["id"]]["quaternion"])
            distance = np.linalg.norm(seen.position - true.position)
            # colour only (no depth), a 400x300 JPEG: measured at most 0.7 % of the distance (480x360 gave at
            # most 1.5 %: 9.5 mm for the box's tag 0.63 m away; 640x480 at most 0.9 %)
            assert distance < 0.001 + 0.02 * np.linalg.norm(tag["position"]), (tag["id"], distance)
            # a 30 mm tag's tilt from one image is ambiguous: IPPE's two solutions mirror its normal about the
            # line of sight, and with the camera square above the table (the home pose) either may win
            # (measured at 400x300: within 6.3 deg of the true normal or of its mirror; 4.7 deg at 480x360)
            assert _normal_error_deg(seen, true, camera.position) < 8.0, tag["id"]


def test_markers_option_keeps_the_named_tags(recording, wrist_camera, capsys):
    assert main(["perceive", str(recording / "wrist"), "--camera", str(wrist_camera), "--markers", "2,13"]) == 0
    out = capsys.readouterr().out
    assert "2 images, tag poses in the camera frame" in out
    # the images show tags 1 and 2 (at 400x300 the corner spot's tag 13 is not found at the image's edge)
    assert out.count("id   2") == 2 and "id  13" not in out and "id   1 " not in out


def test_the_overview_video_is_read_frame_by_frame(recording, tmp_path):
    manifest = json.loads((recording / "recording.json").read_text())
    width, height = manifest["video"]["size"]
    K = intrinsics_from_fov(width, height, 45.0)        # the overview camera's default field of view
    model = CameraModel.from_matrix(width, height, K)
    with open_source(str(recording / "overview.mp4"), model) as source:
        assert isinstance(source, VideoFile)
        shots = list(source)
    assert len(shots) == manifest["video"]["frames"]
    assert shots[0].frame.rgb.shape == (height, width, 3) and shots[-1].frame.time > shots[0].frame.time
    # a live source (the same file through the reader thread a device or stream URL uses) gives the newest
    # images, each once, and then says it has no more
    camera = write_camera(model, tmp_path / "overview.yaml")
    assert main(["perceive", str(recording / "overview.mp4"), "--camera", str(camera), "--frames", "1"]) == 0
    live = LiveCamera(str(recording / "overview.mp4"), model, timeout_s=2.0)
    try:
        first = live.grab()
        assert first is not None and first.frame.rgb.shape == (height, width, 3)
        with pytest.raises(UserError, match="gave no image"):
            for _ in range(len(shots) + 1):
                live.grab()
    finally:
        live.close()


def test_sources_refuse_what_they_cannot_read(tmp_path, wrist_camera, capsys):
    model = CameraModel(640, 480, 600, 600, 320, 240)
    with pytest.raises(UserError, match="no such camera source"):
        open_source(str(tmp_path / "nothing"), model)
    (tmp_path / "empty").mkdir()
    with pytest.raises(UserError, match="holds no images"):
        ImageFolder(tmp_path / "empty", model)
    (tmp_path / "bad").mkdir()
    (tmp_path / "bad" / "a.png").write_bytes(b"not a png")
    assert main(["perceive", str(tmp_path / "bad"), "--camera", str(wrist_camera)]) == 2
    assert "a.png: error: not an image OpenCV can read" in capsys.readouterr().err
    import cv2

    (tmp_path / "small").mkdir()
    cv2.imwrite(str(tmp_path / "small" / "a.png"), np.zeros((240, 320, 3), np.uint8))
    assert main(["perceive", str(tmp_path / "small"), "--camera", str(wrist_camera)]) == 2
    assert "image is 320x240 px but the camera file" in capsys.readouterr().err
    assert main(["perceive", str(tmp_path / "small")]) == 2
    assert "--camera camera.yaml is needed" in capsys.readouterr().err


def test_the_simulated_wrist_camera_gives_poses_in_the_base_frame(capsys):
    assert main(["perceive", f"sim:{SCENE}", "--json", "--markers", "1,2"]) == 0
    report = json.loads(capsys.readouterr().out)
    truth = kinematic_scene(load_scene(SCENE, "pybullet"))["markers"]
    assert report["frame"] == "base"
    tags = report["images"][0]["markers"]
    assert [tag["id"] for tag in tags] == [1, 2]
    for tag in tags:      # RGB-D perception: within 2 mm
        assert np.linalg.norm(np.subtract(tag["position"], truth[tag["id"]]["position"])) < 0.002
