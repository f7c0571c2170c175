"""The wiping plan: rows, zone, further passes through left-over parts, the camera's look-out."""

import numpy as np
import pytest

from skilldsl.geometry import Pose
from skilldsl.wiping.plan import WipePlan
from skilldsl.wiping.tool import tcp_to_pad


def test_rows_zone_and_tool_orientation():
    plan = WipePlan((0.3, -0.1), (0.5, -0.1), rows=3, spacing=0.08)
    start, end = plan.row_points(2)
    assert np.allclose(start, [0.3, 0.06, 0.0]) and np.allclose(end, [0.5, 0.06, 0.0])   # left of +x is +y
    assert plan.in_zone(np.array([[0.51, 0.0], [0.49, 0.0]])).tolist() == [True, False]
    pad = tcp_to_pad(plan.pad_pose(start))
    assert np.allclose(pad.position, start, atol=1e-12)
    assert np.allclose(pad.rotation.apply([1.0, 0, 0]), [1, 0, 0]) and np.allclose(pad.rotation.apply([0, 0, 1.0]),
                                                                                    [0, 0, -1])


def test_covering_pass_runs_through_the_parts_and_starts_behind_them():
    plan = WipePlan((0.3, -0.1), (0.5, -0.1), rows=3, spacing=0.08)
    parts = np.array([[0.28, 0.15], [0.45, -0.1], [0.46, -0.09]])      # one behind the start, out of the band
    again = plan.covering(parts)
    laterals = sorted({round(float((again.row_points(k)[0][:2] - np.array(again.start)) @ [0, 1]), 6)
                       for k in range(3)})
    assert laterals == pytest.approx([0.0, 0.25])                       # the two close parts share a row
    assert again.start[0] == pytest.approx(0.28 - 0.04) and again.end == plan.end
    assert plan.covering(np.zeros((0, 3))) is plan


def test_lookout_aims_the_optical_axis_at_the_area():
    plan = WipePlan((0.48, -0.12), (0.48, 0.10), rows=3)
    hand_eye = Pose([0.075, 0.0, -0.13]).rotated([0.0, 1.0, 0.0], np.radians(-10.0))
    camera = plan.lookout(hand_eye=hand_eye) * hand_eye
    axis = camera.rotation.apply([0, 0, 1.0])
    hit = camera.position + axis * (-camera.position[2] / axis[2])
    aim = plan.area_centre()
    aim = aim - ((aim[:2] - np.array(plan.start)) @ plan.direction[:2] - 0.08) * plan.direction
    assert np.allclose(hit[:2], aim[:2], atol=1e-9)
