"""Evaluation of expressions against an environment: marker poses, offsets, rotations, arithmetic."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from skilldsl.geometry import Pose
from skilldsl.lang.errors import Reporter
from skilldsl.lang.evaluate import EvaluationError, evaluate
from skilldsl.lang.expressions import parse_expression


class Env:
    """A fake environment: the box tag at (1, 0, 0) turned 90 deg about z; parameters; a blackboard."""

    def __init__(self):
        self.poses = {"box": Pose(np.array([1.0, 0.0, 0.0]), Rotation.from_euler("z", 90, degrees=True).as_quat())}
        self.params = {"shift": 0.02, "target": "box"}
        self.board = {"n": 3.0, "v": np.array([1.0, 2.0, 3.0])}
        self.force_value = np.array([3.0, 4.0, 0.0])

    def param(self, name):
        return self.params[name]

    def marker_pose(self, name):
        return self.poses[name]

    def blackboard(self, name):
        return self.board[name]

    def marker_visible(self, name):
        return name in self.poses

    def holding(self):
        return True

    def force(self):
        return self.force_value

    def torque(self):
        return np.zeros(3)

    def tcp_pose(self):
        return Pose(np.array([0.92, 0.2, -0.06]), self.poses["box"].quaternion)

    def predicate(self, name, args):
        return name == "always"


def value(text):
    reporter = Reporter()
    expr = parse_expression(text, reporter)
    assert expr is not None, reporter.diagnostics
    return evaluate(expr, Env())


def test_offset_in_the_tag_axes():
    pose = value("pose(box).offset(0.20, 0.08, -0.06)")
    # tag x axis is world y, tag y axis is world -x
    np.testing.assert_allclose(pose.position, [1.0 - 0.08, 0.20, -0.06], atol=1e-12)
    np.testing.assert_allclose(pose.quaternion, Env().poses["box"].quaternion)


def test_offset_in_world_axes_and_vector_form():
    np.testing.assert_allclose(value("pose(box).offset_world(0.20, 0.08, -0.06)").position, [1.2, 0.08, -0.06])
    np.testing.assert_allclose(value("pose(box).offset((0.2, 0, 0) * 2)").position, [1.0, 0.4, 0.0], atol=1e-12)


def test_pour_goal_shift_then_rotation_about_the_tag_z():
    pose = value("pose(target).offset(0, shift, 0).rotate(z, -120 deg)")
    np.testing.assert_allclose(pose.position, [1.0 - 0.02, 0.0, 0.0], atol=1e-12)
    expected = Rotation.from_euler("z", 90 - 120, degrees=True)
    assert (pose.rotation.inv() * expected).magnitude() < 1e-9


def test_rotate_about_a_local_versus_world_axis():
    local = value("pose(box).rotate(x, 90 deg)")
    world = value("pose(box).rotate_world(x, 90 deg)")
    base = Env().poses["box"].rotation
    assert (local.rotation.inv() * (base * Rotation.from_euler("x", 90, degrees=True))).magnitude() < 1e-9
    assert (world.rotation.inv() * (Rotation.from_euler("x", 90, degrees=True) * base)).magnitude() < 1e-9


@pytest.mark.parametrize("text, expected", [
    ("1 + 2 * 3", 7.0),
    ("(1 + 2) * 3", 9.0),
    ("10 cm + 5 mm", 0.105),
    ("90 deg", math.pi / 2),
    ("1500 ms", 1.5),
    ("bb.n / 2", 1.5),
    ("-bb.n", -3.0),
    ("pose(box).x", 1.0),
    ("(1, 2, 3).y", 2.0),
    ("norm(force())", 5.0),
    ("distance(pose(box), (1, 3, 4))", 5.0),
    ("abs(-2)", 2.0),
])
def test_numbers(text, expected):
    assert value(text) == pytest.approx(expected)


@pytest.mark.parametrize("text, expected", [
    ("bb.n > 2 and not false", True),
    ("bb.n == 3", True),
    ("\"a\" != \"b\"", True),
    ("marker_visible(box)", True),
    ("marker_visible(cup)", False),
    ("holding() or false", True),
    ("force_above(4.9)", True),
    ("force_above(5.1)", False),
    ("near(tcp(), pose(box).offset(0.2, 0.08, -0.06), 1 mm, 1 deg)", True),
    ("near(tcp(), pose(box), 1 cm, 1 deg)", False),
    ("always()", True),
    ("target == box", True),
])
def test_booleans(text, expected):
    assert value(text) is expected


def test_vectors_and_poses():
    np.testing.assert_allclose(value("bb.v + (1, 1, 1) * 2"), [3.0, 4.0, 5.0])
    np.testing.assert_allclose(value("pose(box).position - (1, 0, 0)"), [0.0, 0.0, 0.0])
    pose = value("pose((0.3, 0, 0.2), (180 deg, 0, 0))")
    np.testing.assert_allclose(pose.position, [0.3, 0.0, 0.2])
    assert (pose.rotation.inv() * Rotation.from_euler("x", 180, degrees=True)).magnitude() < 1e-9


def test_division_by_zero_is_an_evaluation_error():
    with pytest.raises(EvaluationError, match="division by zero"):
        value("1 / (bb.n - 3)")
