"""Camera calibration on board images the simulated wrist camera renders: the intrinsics come back."""

from __future__ import annotations

import json

import numpy as np
import pytest
from board_images import SPEC, render_board_views, varied_poses

from skilldsl.calibration.intrinsics import calibrate_camera, coverage_warnings
from skilldsl.cameras.board import BoardDetector, BoardSpec, BoardView
from skilldsl.cameras.model import CameraModel, load_camera, write_camera
from skilldsl.cameras.sources import read_rgb
from skilldsl.cli import main
from skilldsl.errors import UserError


@pytest.fixture(scope="module")
def views(tmp_path_factory):
    return render_board_views(tmp_path_factory.mktemp("board"), varied_poses(12))


def test_calibration_recovers_the_simulated_cameras_intrinsics_within_one_percent(views, tmp_path, capsys):
    files, truth = views
    output = tmp_path / "camera.yaml"
    assert main(["calibrate", "camera", *map(str, files), "--board", str(SPEC), "-o", str(output), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    model = load_camera(output)
    found = np.array([model.fx, model.fy, model.cx, model.cy])
    expected = np.array([truth[0, 0], truth[1, 1], truth[0, 2], truth[1, 2]])
    assert np.all(np.abs(found - expected) <= 0.01 * expected), (found, expected)
    # a pinhole renderer: the radial distortion found moves even the image's corner (extrapolated: few views
    # put corners there) by under 3 px (measured 1.4)
    k1, k2 = model.distortion[:2]
    r2 = (320 / model.fx) ** 2 + (240 / model.fy) ** 2
    assert model.fx * np.sqrt(r2) * abs(k1 * r2 + k2 * r2**2) < 3.0
    assert 0 < report["calibration"]["reprojection_error_px"] < 0.5
    assert report["calibration"]["views"] == 12 and report["warnings"] == []


def test_few_and_alike_views_are_warned_about(tmp_path, capsys):
    alike = [varied_poses(12)[0]] * 4        # four images from one pose, the board facing the camera
    files, _ = render_board_views(tmp_path / "alike", alike)
    assert main(["calibrate", "camera", str(tmp_path / "alike"), "--board", str(SPEC), "-o",
                 str(tmp_path / "camera.yaml")]) == 0
    warnings = capsys.readouterr().err
    assert "only 4 views" in warnings
    assert "too alike" in warnings and "cover" in warnings


def test_varied_views_raise_no_coverage_warning(views):
    files, _ = views
    detector = BoardDetector(SPEC)
    detected = [detector.detect(read_rgb(path)) for path in files]
    assert calibrate_camera(detected, SPEC, (640, 480)).warnings == []


def test_tilts_about_one_axis_only_are_too_alike():
    grid = np.stack(np.meshgrid(np.linspace(5, 635, 8), np.linspace(5, 475, 8)), -1).reshape(-1, 2)
    view = BoardView(np.arange(64), grid, np.zeros((64, 3)), (640, 480))
    one_axis = np.array([[np.radians(a), 0.0, 0.0] for a in (-40, -25, -10, 0, 10, 25, 40, 30, -30, 20)])
    distances = np.column_stack([np.zeros((10, 2)), np.linspace(0.3, 0.6, 10)])
    warnings = coverage_warnings([view] * 10, one_axis, distances, (640, 480))
    assert warnings == ["the views are too alike: the board tilts about one axis only; tilt it left/right and "
                        "towards/away from the camera"]
    tilts = ((-40, 0), (-25, 10), (0, 30), (0, -30), (10, 0), (25, 20), (40, -20), (30, 5), (0, 0), (5, 5))
    two_axes = np.radians([[a, b, 0.0] for a, b in tilts])
    assert coverage_warnings([view] * 10, two_axes, distances, (640, 480)) == []


def test_board_specs_are_checked():
    assert BoardSpec.parse("charuco:5x7,0.03,0.022,DICT_4X4_50").squares == (5, 7)
    for text, message in (("chess:7x5", "expected charuco:"), ("charuco:7x5,0.04,0.05", "marker side < square"),
                          ("charuco:7x5,0.04,0.03,DICT_NOPE", "unknown ArUco dictionary"),
                          ("charuco:20x20,0.04,0.03,DICT_4X4_50", "fewer than the 200 markers")):
        with pytest.raises(UserError, match=message):
            BoardSpec.parse(text)


def test_images_without_the_board_are_listed_and_too_few_views_refused(tmp_path, capsys):
    files, _ = render_board_views(tmp_path / "two", varied_poses(12)[:2])
    blank = tmp_path / "two" / "blank.png"
    blank.write_bytes(files[0].read_bytes())
    import cv2

    cv2.imwrite(str(blank), np.full((480, 640, 3), 128, np.uint8))
    assert main(["calibrate", "camera", str(tmp_path / "two"), "--board", str(SPEC), "-o",
                 str(tmp_path / "c.yaml")]) == 2
    assert "2 usable views" in capsys.readouterr().err
    assert not (tmp_path / "c.yaml").exists()


def test_the_output_may_not_be_an_input_image(views, capsys):
    files, _ = views
    assert main(["calibrate", "camera", *map(str, files), "--board", str(SPEC), "-o", str(files[0])]) == 2
    assert "input" in capsys.readouterr().err


def test_camera_files_round_trip_and_their_errors_are_located(tmp_path):
    model = CameraModel(640, 480, 600.5, 601.0, 319.5, 240.25, (0.1, -0.2, 0.001, -0.002, 0.05), name="wrist",
                        calibration={"views": 12})
    path = write_camera(model, tmp_path / "camera.yaml")
    again = load_camera(path)
    assert (again.fx, again.fy, again.cx, again.cy, again.distortion) == (600.5, 601.0, 319.5, 240.25,
                                                                          model.distortion)
    broken = tmp_path / "broken.yaml"
    broken.write_text("image: {width: 640, height: 480}\nintrinsics:\n  fx: 600\n  fy: -1\n  cx: 320\n  cy: 240\n")
    with pytest.raises(UserError) as error:
        load_camera(broken)
    assert str(error.value).startswith(f"{broken}:4:7: error: intrinsics.fy")
