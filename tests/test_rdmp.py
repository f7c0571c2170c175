"""The ``rdmp`` encoder: shape rotated and scaled with the start->goal displacement, never distorted.

Expectations are built analytically from the demonstration: for a new start x0 and goal g the motion must be
x0 + M (x_d(t) - x0_d) with M the rotation/scaling that takes the demonstrated displacement onto the new one.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from skilldsl.demos import Trajectory
from skilldsl.encoders import load_encoder, make_encoder
from skilldsl.encoders.rdmp import RotationDMP, minimal_rotation, shape_frame
from skilldsl.errors import UserError
from skilldsl.geometry import Pose

X0 = np.array([0.30, 0.00, 0.20])
SPAN = np.array([0.30, 0.00, 0.00])  # demonstrated start -> goal: 0.3 m along world x
DT = 0.01


def min_jerk(u: np.ndarray) -> np.ndarray:
    return 10 * u**3 - 15 * u**4 + 6 * u**5


def demo(start=X0, span=SPAN, duration: float = 2.0, wave: float = 0.06, lift: float = 0.05) -> Trajectory:
    """From ``start`` by ``span`` (minimum jerk) with a lateral S-wave along y and a lift along z, turning
    about z; sampled on the encoders' grid (DT) so that rollouts can be compared sample by sample."""
    t = np.arange(0.0, duration + 1e-9, DT)
    u = t / t[-1]
    s = min_jerk(u)
    position = np.asarray(start) + np.outer(s, span)
    position[:, 1] += wave * np.sin(2 * np.pi * s)
    position[:, 2] += lift * 64 * u**3 * (1 - u) ** 3
    rotation = Rotation.from_rotvec(np.outer(s, [0.0, 0.0, 0.4])) * Rotation.from_euler("x", 180, degrees=True)
    return Trajectory(t, position, rotation.as_quat(), np.ones_like(t))


def rollout(enc, d: Trajectory, start, goal, **params) -> np.ndarray:
    """Positions generated from ``start`` to ``goal`` on the demonstration's time grid (first len(d) samples)."""
    traj = enc.generate(Pose(start, d.start.quaternion), Pose(goal, d.goal.quaternion), duration=d.duration,
                        dt=DT, **params)
    assert np.allclose(traj.t[: len(d)], d.t)
    return traj.position[: len(d)]


def mapped(d: Trajectory, start, matrix) -> np.ndarray:
    """The demonstration moved to ``start`` and transformed by ``matrix`` about its start."""
    return np.asarray(start) + (d.position - d.position[0]) @ np.asarray(matrix).T


def max_error(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.linalg.norm(a - b, axis=1).max())


@pytest.fixture(scope="module")
def d() -> Trajectory:
    return demo()


@pytest.fixture(scope="module")
def fitted(d):
    return RotationDMP().fit([d]), make_encoder("dmp").fit([d])


@pytest.mark.parametrize("rotation", [Rotation.from_euler("z", 90, degrees=True),
                                      Rotation.from_euler("z", -135, degrees=True),
                                      # about an axis perpendicular to the motion: also the minimal rotation
                                      Rotation.from_euler("y", 60, degrees=True)])
def test_rotated_goal_gives_the_rotated_shape_and_plain_dmp_distorts_it(d, fitted, rotation):
    rdmp, dmp = fitted
    start = X0 + [0.05, -0.1, 0.02]
    goal = start + rotation.apply(SPAN)
    expected = mapped(d, start, rotation.as_matrix())
    reproduction = rollout(rdmp, d, d.position[0], d.position[-1])
    rotated = rollout(rdmp, d, start, goal)
    rdmp_error = max_error(rotated, expected)
    dmp_error = max_error(rollout(dmp, d, start, goal), expected)
    # no error beyond the reproduction error: the rotated rollout is the rotated reproduction
    assert rdmp_error < 1e-3 and rdmp_error < 1.01 * max_error(reproduction, d.position) + 1e-6
    assert max_error(rotated, mapped(Trajectory(d.t, reproduction, d.quaternion, d.gripper), start,
                                     rotation.as_matrix())) < 1e-9
    assert dmp_error > 100 * rdmp_error


@pytest.mark.parametrize("shape_scale", [(1.0, 1.0), (0.3, 2.5)])
def test_converges_to_a_new_goal_within_a_millimetre(d, fitted, shape_scale):
    rdmp, _ = fitted
    start = Pose(X0 + [0.1, 0.05, -0.02], d.start.quaternion)
    goal = Pose(X0 + [-0.15, 0.3, 0.1], Rotation.from_euler("xz", [170, 40], degrees=True).as_quat())
    traj = rdmp.generate(start, goal, duration=1.2, shape_scale=shape_scale)
    assert np.linalg.norm(traj.position[-1] - goal.position) < 1e-3
    assert np.allclose(traj.position[0], start.position, atol=1e-12)
    assert 1.2 <= traj.t[-1] <= rdmp.max_duration_factor * 1.2 + 1e-9


def test_longer_displacement_scales_the_shape_uniformly(d, fitted):
    rdmp, _ = fitted
    start = X0 - [0.1, 0.0, 0.0]
    goal = start + 1.5 * SPAN
    assert max_error(rollout(rdmp, d, start, goal), mapped(d, start, 1.5 * np.eye(3))) < 2e-3


@pytest.mark.parametrize("b, c", [(2.0, 1.0), (1.0, 3.0), (0.5, 0.0), (-1.0, 1.0)])
def test_shape_scale_scales_width_and_height(d, fitted, b, c):
    rdmp, _ = fitted
    # demonstrated direction x: width is y, height is z
    out = rollout(rdmp, d, d.position[0], d.position[-1], shape_scale=(b, c))
    assert max_error(out, mapped(d, d.position[0], np.diag([1.0, b, c]))) < 1e-3 * max(1.0, abs(b), abs(c))


def test_shape_scale_follows_the_rotated_direction(d, fitted):
    rdmp, _ = fitted
    rotation = Rotation.from_euler("z", 90, degrees=True).as_matrix()
    goal = X0 + rotation @ SPAN
    # scale in the demonstration's frame, then rotate: the width now lies along world x
    expected = mapped(d, X0, rotation @ np.diag([1.0, 2.0, 0.5]))
    assert max_error(rollout(rdmp, d, X0, goal, shape_scale=(2.0, 0.5)), expected) < 2e-3


def test_antiparallel_goal_turns_the_shape_about_up_keeping_it_upright(d, fitted):
    rdmp, _ = fitted
    out = rollout(rdmp, d, X0, X0 - SPAN)
    expected = mapped(d, X0, np.diag([-1.0, -1.0, 1.0]))  # half turn about world z
    assert max_error(out, expected) < 1.5e-3
    assert out[:, 2].max() > X0[2] + 0.04  # the lift still points up


def test_same_direction_and_length_is_the_plain_dmp(d, fitted):
    rdmp, dmp = fitted
    start = X0 + [0.1, 0.2, -0.05]
    a = rollout(rdmp, d, start, start + SPAN)
    b = rollout(dmp, d, start, start + SPAN)
    assert np.allclose(a, b, atol=1e-12)


def test_orientation_part_is_a_plain_dmp(d, fitted):
    rdmp, dmp = fitted
    start, goal = Pose(X0, d.start.quaternion), Pose(X0 + [0.0, 0.3, 0.0], Rotation.random(random_state=1).as_quat())
    a, b = rdmp.generate(start, goal, dt=DT), dmp.generate(start, goal, dt=DT)
    assert np.allclose(a.quaternion, b.quaternion, atol=1e-12)


def test_zero_length_demonstration_keeps_the_demonstrated_shape():
    loop = demo(span=np.zeros(3), wave=0.05, lift=0.04)  # a closed loop: start == goal
    rdmp, dmp = RotationDMP().fit([loop]), make_encoder("dmp").fit([loop])
    start = X0 + [0.1, 0.1, 0.0]
    for goal in (start, start + [0.0, 0.0, 0.05]):
        a, b = rollout(rdmp, loop, start, goal), rollout(dmp, loop, start, goal)
        assert np.all(np.isfinite(a)) and np.allclose(a, b, atol=1e-12)
    assert max_error(rollout(rdmp, loop, start, start), mapped(loop, start, np.eye(3))) < 1e-3


def test_zero_length_goal_collapses_the_shape_to_the_start(d, fitted):
    rdmp, _ = fitted
    traj = rdmp.generate(Pose(X0, d.start.quaternion), Pose(X0, d.start.quaternion), dt=DT)
    assert np.all(np.isfinite(traj.position))
    assert np.abs(traj.position - X0).max() < 1e-12  # s_g = 0 (eq. 7): no forcing, start is the goal


def test_vertical_motion_has_a_well_defined_shape_frame():
    up = demo(span=np.array([0.0, 0.0, 0.25]), wave=0.04, lift=0.0)
    rdmp = RotationDMP().fit([up])
    out = rollout(rdmp, up, X0, X0 + [0.0, 0.0, 0.25], shape_scale=(2.0, 1.0))
    # direction z: height e3 = x (closest to world x), width e2 = e3 x e1 = x cross z = -y
    assert max_error(out, mapped(up, X0, np.diag([1.0, 2.0, 1.0]))) < 2e-3


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(-1, 1), min_size=6, max_size=6))
def test_minimal_rotation_maps_direction_by_the_angle_between(values):
    a, b = np.array(values[:3]), np.array(values[3:])
    if np.linalg.norm(a) < 1e-3 or np.linalg.norm(b) < 1e-3:
        return
    a, b = a / np.linalg.norm(a), b / np.linalg.norm(b)
    r = minimal_rotation(a, b)
    assert np.allclose(r @ r.T, np.eye(3), atol=1e-9) and np.isclose(np.linalg.det(r), 1.0)
    assert np.allclose(r @ a, b, atol=1e-9)
    angle = np.linalg.norm(Rotation.from_matrix(r).as_rotvec())
    assert np.isclose(angle, np.arccos(np.clip(a @ b, -1, 1)), atol=1e-6)
    frame = shape_frame(b)
    assert np.allclose(frame @ frame.T, np.eye(3), atol=1e-9) and np.isclose(np.linalg.det(frame), 1.0)
    assert np.allclose(frame[0], b)
    if abs(b[2]) < 0.999:  # height axis: world up with its component along the motion removed
        up = np.array([0.0, 0.0, 1.0]) - b[2] * b
        assert np.allclose(frame[2], up / np.linalg.norm(up), atol=1e-9)


def test_minimal_rotation_of_opposite_directions_is_a_half_turn_about_up():
    r = minimal_rotation(np.array([1.0, 0.0, 0.0]), np.array([-1.0, 0.0, 0.0]))
    assert np.allclose(r, np.diag([-1.0, -1.0, 1.0]), atol=1e-12)
    r = minimal_rotation(np.array([0.0, 0.0, 1.0]), np.array([0.0, 0.0, -1.0]))  # vertical: about x
    assert np.allclose(r, np.diag([1.0, -1.0, -1.0]), atol=1e-12)


def test_save_load_round_trip_with_shape_scale(d, fitted, tmp_path):
    rdmp, _ = fitted
    rdmp.save(tmp_path / "rdmp.model")
    loaded = load_encoder(tmp_path / "rdmp.model")
    assert isinstance(loaded, RotationDMP)
    start, goal = Pose(X0, d.start.quaternion), Pose(X0 + [0.1, 0.25, 0.05], d.goal.quaternion)
    a = rdmp.generate(start, goal, shape_scale=(1.5, 0.7))
    b = loaded.generate(start, goal, shape_scale=(1.5, 0.7))
    assert np.array_equal(a.t, b.t) and np.array_equal(a.position, b.position)
    assert np.array_equal(a.quaternion, b.quaternion)


@pytest.mark.parametrize("min_span", [0.0, -1.0, "1 mm"])
def test_invalid_min_span_is_a_user_error(d, min_span):
    with pytest.raises(UserError, match="min_span"):
        RotationDMP(min_span=min_span).fit([d])


@pytest.mark.parametrize("params", [{"speed": 2.0}, {"shape_scale": (1.0,)}, {"shape_scale": "11"},
                                    {"shape_scale": (1.0, float("nan"))}])
def test_bad_generate_parameters_are_user_errors(d, fitted, params):
    rdmp, _ = fitted
    with pytest.raises(UserError):
        rdmp.generate(d.start, d.goal, **params)


def test_demonstrations_taught_in_different_directions_each_reproduce_themselves(d):
    # one shape (an S-wave across the motion, a lift) taught turned towards four horizontal directions and
    # scaled to four lengths, as place_release's transfers go sideways every way: averaged in world axes the
    # shapes cancel and the mean displacement shrinks; averaged in the shape's own frame each demonstration
    # is reproduced as it was taught
    taught = []
    for k, (angle, length) in enumerate([(0, 1.0), (90, 0.5), (180, 0.8), (-90, 0.6)]):
        matrix = length * Rotation.from_euler("z", angle, degrees=True).as_matrix()
        position = mapped(d, X0 + [0.02 * k, 0.01 * k, 0.0], matrix)
        taught.append(Trajectory(d.t, position, d.quaternion, d.gripper))
    enc = RotationDMP().fit(taught)
    for demonstration in taught:
        reproduced = rollout(enc, demonstration, demonstration.position[0], demonstration.position[-1])
        assert max_error(reproduced, demonstration.position) < 1e-3
    assert np.linalg.norm(enc.goal_[:3] - enc.start_[:3]) == pytest.approx(0.3 * np.mean([1.0, 0.5, 0.8, 0.6]))
