"""Reproduction and success metrics against analytic values (eqs. 11-15 of the comparative study)."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from skilldsl.demos import Trajectory
from skilldsl.evaluation.metrics import (
    align_by_phase,
    align_by_time,
    chained,
    hausdorff,
    jerk,
    rmse_orientation_deg,
    rmse_position,
    ssr,
    tsr,
)


def curve(t, offset=(0.0, 0.0, 0.0), rotation=None):
    """A smooth 3-D curve and turning orientation parameterised by the phase of the time stamps ``t``."""
    t = np.asarray(t, dtype=float)
    phase = (t - t[0]) / (t[-1] - t[0])
    position = np.column_stack([0.3 * phase, 0.1 * np.sin(np.pi * phase), 0.05 * phase**2]) + offset
    rot = Rotation.from_euler("z", (40 * phase)[:, None], degrees=True)
    if rotation is not None:
        rot = rot * rotation
    return Trajectory(t, position, rot.as_quat(), np.ones_like(t))


def test_identical_trajectories_have_zero_errors():
    demo = curve(np.linspace(0, 2, 101))
    assert rmse_position(demo, demo) == 0.0
    assert rmse_orientation_deg(demo, demo) == pytest.approx(0.0, abs=1e-6)
    assert hausdorff(demo, demo) == 0.0


def test_constant_position_offset_gives_its_norm():
    demo = curve(np.linspace(0, 2, 101))
    shifted = curve(np.linspace(0, 2, 101), offset=(0.003, -0.004, 0.0))
    assert rmse_position(demo, shifted) == pytest.approx(0.005, rel=1e-9)


def test_constant_orientation_offset_gives_its_angle_and_ignores_signs():
    t = np.linspace(0, 2, 101)
    demo = curve(t)
    tilted = curve(t, rotation=Rotation.from_rotvec(np.radians(10.0) * np.array([1.0, 2.0, 2.0]) / 3.0))
    assert rmse_orientation_deg(demo, tilted) == pytest.approx(10.0, rel=1e-4)
    flipped = Trajectory(t, demo.position, -demo.quaternion, demo.gripper)
    assert rmse_orientation_deg(demo, flipped) == pytest.approx(0.0, abs=1e-6)


def test_alignment_by_phase_makes_speed_and_sampling_irrelevant():
    demo = curve(np.linspace(0.0, 2.0, 201))
    slower_coarser = curve(np.linspace(5.0, 8.0, 77))  # same path, other clock, duration and period
    aligned = align_by_phase(demo, slower_coarser)
    assert len(aligned) == len(demo)
    np.testing.assert_array_equal(aligned.t, demo.t)
    np.testing.assert_allclose(aligned.position[[0, -1]], demo.position[[0, -1]], atol=1e-12)
    # Linear interpolation of a smooth curve at 77 samples: errors of order (1/76)^2 * curvature.
    assert rmse_position(demo, slower_coarser) < 2e-4
    assert rmse_orientation_deg(demo, slower_coarser) < 1e-6  # SLERP of a constant-rate turn is exact


def test_hausdorff_of_parallel_segments_and_of_a_longer_path():
    t = np.linspace(0, 1, 51)
    line = Trajectory(t, np.column_stack([t, 0 * t, 0 * t]), np.tile([0, 0, 0, 1.0], (51, 1)), np.ones(51))
    parallel = Trajectory(t, line.position + [0, 0.02, 0], line.quaternion, line.gripper)
    longer = Trajectory(t, line.position * [2.0, 1, 1], line.quaternion, line.gripper)
    assert hausdorff(line, parallel) == pytest.approx(0.02)
    # Every point of `line` lies on `longer`, but longer's far end is 1 m from line's end: symmetric d_H = 1.
    assert hausdorff(line, longer) == pytest.approx(1.0)
    assert hausdorff(longer, line) == pytest.approx(1.0)


def test_hausdorff_is_time_independent():
    demo = curve(np.linspace(0, 2, 101))
    reversed_time = Trajectory(demo.t, demo.position[::-1], demo.quaternion[::-1], demo.gripper)
    assert hausdorff(demo, reversed_time) == 0.0
    assert rmse_position(demo, reversed_time) > 0.05


@pytest.mark.parametrize("uniform", [True, False])
def test_jerk_of_a_cubic_is_exact_also_on_irregular_time_stamps(uniform):
    rng = np.random.default_rng(3)
    t = np.linspace(0, 1.5, 60) if uniform else np.sort(np.concatenate([[0, 1.5], rng.uniform(0, 1.5, 58)]))
    a = np.array([0.2, -0.1, 0.05])
    position = np.outer(t**3, a) + np.outer(t**2, [1.0, 2.0, 3.0])
    traj = Trajectory(t, position, np.tile([0, 0, 0, 1.0], (len(t), 1)), np.ones(len(t)))
    expected = np.sum((6 * a) ** 2) * 1.5  # constant jerk 6a over T = 1.5 s
    assert jerk(traj) == pytest.approx(expected, rel=1e-9)


def test_jerk_of_minimum_jerk_motion_is_720_d2_over_t5():
    distance, duration = 0.4, 2.0
    t = np.linspace(0, duration, 2001)
    tau = t / duration
    x = distance * (10 * tau**3 - 15 * tau**4 + 6 * tau**5)
    traj = Trajectory(t, np.column_stack([x, 0 * x, 0 * x]), np.tile([0, 0, 0, 1.0], (len(t), 1)), np.ones(len(t)))
    assert jerk(traj) == pytest.approx(720 * distance**2 / duration**5, rel=1e-2)


def test_jerk_of_straight_constant_velocity_motion_is_zero():
    t = np.linspace(0, 1, 30)
    traj = Trajectory(t, np.outer(t, [0.1, 0.2, 0.3]), np.tile([0, 0, 0, 1.0], (30, 1)), np.ones(30))
    assert jerk(traj) == pytest.approx(0.0, abs=1e-9)


def test_success_rates():
    assert tsr([True, False, True, True]) == 0.75
    assert tsr(iter([1, 0])) == 0.5
    rates = ssr({"PICK": [True, True, True, False], "PLACE": [True, False, False, False], "POUR": [False] * 4})
    assert rates == {"PICK": 0.75, "PLACE": 0.25, "POUR": 0.0}
    with pytest.raises(ValueError):
        tsr([])


def test_a_skill_after_an_earlier_failure_is_no_success():
    # execution 2: PLACE and POUR reached their goals after a failed PICK; execution 3: POUR after a failed
    # PLACE. As in the study, neither counts (Table VI's SSR), whatever the later skills' own outcomes
    rates = ssr({"PICK": [True, False, True, True], "PLACE": [True, True, False, True],
                 "POUR": [True, True, True, False]})
    assert rates == {"PICK": 0.75, "PLACE": 0.5, "POUR": 0.25}
    assert chained({"pick": True, "place": False, "pour": True}) == {"pick": True, "place": False, "pour": False}
    # the order of the mapping is the order of execution
    assert ssr({"POUR": [True], "PICK": [False]}) == {"POUR": 1.0, "PICK": 0.0}
    with pytest.raises(ValueError, match="one outcome per execution"):
        ssr({"PICK": [True, True], "PLACE": [True]})


def test_time_alignment_ignores_a_convergence_tail_that_phase_alignment_compresses():
    demo = curve(np.linspace(0.0, 2.0, 101))
    tail_t = np.linspace(2.02, 2.8, 40)
    with_tail = Trajectory(np.concatenate([demo.t, tail_t]),
                           np.vstack([demo.position, np.tile(demo.position[-1], (40, 1))]),
                           np.vstack([demo.quaternion, np.tile(demo.quaternion[-1], (40, 1))]), np.ones(141))
    assert rmse_position(demo, with_tail, align="time") == pytest.approx(0.0, abs=1e-12)
    assert rmse_orientation_deg(demo, with_tail, align="time") == pytest.approx(0.0, abs=1e-6)
    assert rmse_position(demo, with_tail) > 0.01  # by phase the motion part is compressed into 2/2.8
    # a shorter generated trajectory is held at its last sample
    short = Trajectory(demo.t[:51] + 7.0, demo.position[:51], demo.quaternion[:51], demo.gripper[:51])
    held = align_by_time(demo, short)
    np.testing.assert_array_equal(held.position[51:], np.tile(demo.position[50], (50, 1)))
    with pytest.raises(ValueError, match="align"):
        rmse_position(demo, demo, align="arc")
