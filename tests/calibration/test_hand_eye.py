"""Hand-eye calibration: exact on synthetic poses, within 2 mm / 0.5 deg of the simulated cell's true mount
from views it collects with image noise, and the robot file it writes."""

from __future__ import annotations

import json

import numpy as np
import pytest
import yaml
from scipy.spatial.transform import Rotation

from skilldsl.calibration.hand_eye import METHODS, calibrate_hand_eye
from skilldsl.calibration.simulated import collect_simulated_views
from skilldsl.cameras.board import BoardSpec
from skilldsl.cameras.model import CameraModel, write_camera
from skilldsl.cli import main
from skilldsl.geometry import Pose
from skilldsl.sim.description import ROBOTS_DIR, load_robot

SPEC = BoardSpec.parse("charuco:9x7,0.03,0.022")
TRUE_MOUNT = load_robot("xarm6").camera_mount      # the constant of the robot file the simulated camera uses
SHIPPED = ROBOTS_DIR / "xarm6.yaml"


def test_exact_poses_give_the_mount_back_with_every_method():
    rng = np.random.default_rng(3)
    mount = Pose([0.07, -0.01, -0.12], Rotation.from_euler("xyz", [3, -12, 5], degrees=True).as_quat())
    board = Pose([0.45, 0.02, 0.0], Rotation.from_euler("x", 180, degrees=True).as_quat())
    down = Rotation.from_euler("x", 180, degrees=True)
    turns = Rotation.from_rotvec(rng.uniform(-0.5, 0.5, (10, 3)))
    tcps = [Pose(rng.uniform([0.3, -0.2, 0.4], [0.5, 0.2, 0.6]), (down * turn).as_quat()) for turn in turns]
    seen = [(tcp * mount).inverse() * board for tcp in tcps]
    for method in METHODS:
        result = calibrate_hand_eye(tcps, seen, method)
        distance, angle = result.mount.distance_to(mount)
        assert distance < 1e-6 and angle < 1e-4, method
        assert result.spread_m < 1e-6 and result.warnings == []


@pytest.fixture(scope="module")
def noisy_views():
    """Views the simulated cell collects with pixel noise of 4 levels (twice the cell's default)."""
    return collect_simulated_views(SPEC, count=10, seed=0, rgb_noise=4.0)


@pytest.mark.parametrize("method", ["tsai", "park", "daniilidis"])
def test_views_collected_in_the_simulated_cell_give_its_true_mount(noisy_views, method):
    assert len(noisy_views) >= 8
    result = calibrate_hand_eye([v.tcp for v in noisy_views], [v.board_in_camera for v in noisy_views], method)
    distance, angle = result.mount.distance_to(TRUE_MOUNT)
    assert distance < 0.002 and angle < 0.5, (distance, angle)      # measured: 0.2-0.6 mm, under 0.15 deg
    assert result.spread_m < 0.002 and result.warnings == []


def test_the_command_writes_a_robot_file_with_the_mount_and_views_it_can_read_back(tmp_path, capsys):
    output, views = tmp_path / "xarm6_sim.yaml", tmp_path / "views"
    assert main(["calibrate", "hand-eye", "--sim", "--board", str(SPEC), "--count", "8", "--save-views",
                 str(views), "-o", str(output), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    calibrated = load_robot(str(output))
    assert calibrated.camera_mount.distance_to(TRUE_MOUNT)[0] < 0.002
    assert report["change_from_input_mm"] < 2.0
    # everything but the mount is the shipped robot's
    shipped, written = (yaml.safe_load(open(p)) for p in (SHIPPED, output))
    assert {k: v for k, v in written.items() if k != "camera"} == {k: v for k, v in shipped.items() if k != "camera"}

    # the saved views (PNG images and TCP poses) give the same mount from files, with the camera's file
    camera = load_robot("xarm6")
    from skilldsl.sim.camera import TINY_RENDERER_PIXEL_OFFSET, intrinsics_from_fov

    K = intrinsics_from_fov(camera.camera_width, camera.camera_height, camera.camera_fov_deg,
                            TINY_RENDERER_PIXEL_OFFSET)
    camera_file = write_camera(CameraModel.from_matrix(camera.camera_width, camera.camera_height, K),
                               tmp_path / "camera.yaml")
    again = tmp_path / "from_files.yaml"
    assert main(["calibrate", "hand-eye", "--views", str(views / "views.yaml"), "--camera", str(camera_file),
                 "--board", str(SPEC), "-o", str(again)]) == 0
    assert load_robot(str(again)).camera_mount.distance_to(calibrated.camera_mount)[0] < 1e-5
    assert "camera mount (tsai, 8 views)" in capsys.readouterr().out


def test_the_input_robot_file_is_never_the_output(tmp_path, capsys):
    source = tmp_path / "mine.yaml"
    source.write_text(SHIPPED.read_text())
    assert main(["calibrate", "hand-eye", "--sim", "--board", str(SPEC), "--arm", str(source), "-o",
                 str(source)]) == 2
    assert "input" in capsys.readouterr().err


def test_views_files_are_checked_with_located_errors(tmp_path, capsys):
    views = tmp_path / "views.yaml"
    views.write_text("views:\n  - image: a.png\n    tcp: {position: [0.1, 0.2]}\n")
    camera = write_camera(CameraModel(640, 480, 600, 600, 320, 240), tmp_path / "camera.yaml")
    assert main(["calibrate", "hand-eye", "--views", str(views), "--camera", str(camera), "--board", str(SPEC),
                 "-o", str(tmp_path / "out.yaml")]) == 2
    assert f"{views}:3:21: error: views[0].tcp.position: [0.1, 0.2] is too short" in capsys.readouterr().err
