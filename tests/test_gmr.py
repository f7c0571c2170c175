"""Gaussian mixture regression and the ``gmr`` encoder.

The regression is checked against independent computations (the analytic conditional of one Gaussian, a
slow per-point loop with scipy densities for a mixture), the encoder against analytic demonstrations.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from scipy.stats import multivariate_normal

from skilldsl.demos import Trajectory
from skilldsl.encoders import _gaussian, load_encoder, make_encoder
from skilldsl.encoders.gmr import GMREncoder, minimum_jerk, time_grid
from skilldsl.errors import UserError
from skilldsl.geometry import Pose, angle_between_deg


# --- fixtures -------------------------------------------------------------------------------------------
def random_spd(rng: np.random.Generator, d: int) -> np.ndarray:
    a = rng.normal(size=(d, d))
    return a @ a.T + 0.5 * np.eye(d)


def analytic_demo(start, goal, duration: float, lift: float, yaw: float, n: int = 121) -> Trajectory:
    """Minimum-jerk reach from ``start`` to ``goal`` [m] with a lift bump [m] and a yaw turn [rad]."""
    t = np.linspace(0.0, duration, n)
    s = minimum_jerk(t / duration)
    position = np.asarray(start) + np.outer(s, np.subtract(goal, start))
    position[:, 2] += lift * 64 * (t / duration) ** 3 * (1 - t / duration) ** 3
    quaternion = (Rotation.from_euler("z", (yaw * s)[:, None]) * Rotation.from_euler("x", np.pi)).as_quat()
    gripper = np.where(t / duration < 0.7, 1.0, 0.0)
    return Trajectory(t, position, quaternion, gripper)


DEMO_SPECS = [((0.30, -0.10, 0.20), (0.45, 0.10, 0.05), 2.0, 0.06, 0.50),
              ((0.32, -0.12, 0.22), (0.47, 0.08, 0.06), 2.2, 0.05, 0.45),
              ((0.28, -0.08, 0.19), (0.44, 0.12, 0.04), 1.9, 0.07, 0.55),
              ((0.31, -0.06, 0.21), (0.43, 0.11, 0.05), 2.1, 0.06, 0.48),
              ((0.29, -0.11, 0.20), (0.46, 0.09, 0.06), 2.3, 0.05, 0.52)]


@pytest.fixture(scope="module")
def demos() -> list[Trajectory]:
    return [analytic_demo(*spec) for spec in DEMO_SPECS]


@pytest.fixture(scope="module")
def fitted(demos) -> GMREncoder:
    return make_encoder("gmr", n_components=6).fit(demos)


def rmse(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.sum((a - b) ** 2, axis=1))))


# --- regression math ------------------------------------------------------------------------------------
@pytest.mark.parametrize("n_in", [1, 2])
def test_single_gaussian_conditional_is_analytic(n_in):
    rng = np.random.default_rng(n_in)
    cov = random_spd(rng, 7)
    mu = rng.normal(size=7)
    x = rng.normal(size=(20, n_in))
    mean, c = _gaussian.condition(np.ones(1), mu[None], cov[None], x)
    s_xx, s_yx, s_yy = cov[:n_in, :n_in], cov[n_in:, :n_in], cov[n_in:, n_in:]
    expected_mean = mu[n_in:] + (x - mu[:n_in]) @ (s_yx @ np.linalg.inv(s_xx)).T
    expected_cov = s_yy - s_yx @ np.linalg.inv(s_xx) @ s_yx.T
    np.testing.assert_allclose(mean, expected_mean, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(c, np.broadcast_to(expected_cov, c.shape), rtol=1e-10, atol=1e-12)


def slow_mixture_conditional(weights, means, covs, x: float):
    """p(y | x) moments for scalar input x, one component at a time with scipy densities."""
    resp, cmeans, ccovs = [], [], []
    for w, mu, cov in zip(weights, means, covs, strict=True):
        resp.append(w * multivariate_normal(mu[0], cov[0, 0]).pdf(x))
        cmeans.append(mu[1:] + cov[1:, 0] / cov[0, 0] * (x - mu[0]))
        ccovs.append(cov[1:, 1:] - np.outer(cov[1:, 0], cov[0, 1:]) / cov[0, 0])
    resp = np.array(resp) / np.sum(resp)
    mean = sum(h * m for h, m in zip(resp, cmeans, strict=True))
    second = sum(h * (c + np.outer(m, m)) for h, m, c in zip(resp, cmeans, ccovs, strict=True))
    return mean, second - np.outer(mean, mean)


def test_two_component_mixture_matches_per_point_loop():
    rng = np.random.default_rng(3)
    weights = np.array([0.35, 0.65])
    means = rng.normal(size=(2, 7))
    means[:, 0] = [0.2, 0.8]
    covs = np.stack([random_spd(rng, 7) * 0.05 for _ in range(2)])
    phases = np.linspace(0.0, 1.0, 50)
    mean, cov = _gaussian.condition(weights, means, covs, phases[:, None])
    for i, x in enumerate(phases):
        expected_mean, expected_cov = slow_mixture_conditional(weights, means, covs, x)
        np.testing.assert_allclose(mean[i], expected_mean, rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(cov[i], expected_cov, rtol=1e-8, atol=1e-12)


def test_responsibilities_stay_finite_far_from_every_component():
    means = np.array([[0.0], [1.0]])
    covs = np.array([[[1e-4]], [[1e-4]]])
    x = np.array([[-50.0], [0.4], [60.0]])   # the densities underflow to exactly 0 at the outer points
    assert multivariate_normal(0.0, 1e-4).pdf(60.0) == 0.0
    resp = np.exp(_gaussian.log_responsibilities(np.array([0.5, 0.5]), means, covs, x))
    assert np.all(np.isfinite(resp))
    np.testing.assert_allclose(resp.sum(axis=1), 1.0)
    assert resp[0, 0] > 0.999 and resp[2, 1] > 0.999 and resp[1, 0] > resp[1, 1]


def test_fitted_conditional_covariances_are_symmetric_psd(fitted):
    _, cov = fitted.regress(np.linspace(-0.2, 1.2, 300))
    np.testing.assert_array_equal(cov, np.swapaxes(cov, 1, 2))
    assert np.linalg.eigvalsh(cov).min() >= -1e-15


def test_elbow_rule_on_known_curves():
    assert _gaussian.elbow_index([0.0, 60.0, 100.0, 101.0, 102.0, 103.0]) == 2
    assert _gaussian.elbow_index([5.0, 5.0, 5.0]) == 0            # no gain: the simplest model
    assert _gaussian.elbow_index([0.0, 90.0, 80.0, 100.0]) == 1   # EM dip is ignored (running maximum)


def test_elbow_selects_three_well_separated_clusters():
    rng = np.random.default_rng(0)
    data = np.vstack([rng.normal(c, 0.3, (100, 4)) for c in ([0, 0, 0, 0], [5, 5, 0, 0], [0, 5, 5, 5])])
    k, curve = _gaussian.select_n_components(data, 8)
    assert k == 3 and curve.shape == (8,)


# --- encoder --------------------------------------------------------------------------------------------
def cluster_demo(rng: np.random.Generator, n: int = 150) -> Trajectory:
    """Dwell at three well-separated poses, one third of the motion each (with sensor noise)."""
    centres = np.array([[0.3, -0.2, 0.1], [0.5, 0.0, 0.3], [0.3, 0.2, 0.1]])
    t = np.linspace(0.0, 3.0, n)
    position = centres[np.minimum(t // 1.0, 2).astype(int)] + rng.normal(0, 0.003, (n, 3))
    return Trajectory(t, position, Rotation.from_rotvec(rng.normal(0, 0.01, (n, 3))).as_quat(), np.ones(n))


def test_auto_components_finds_three_dwell_clusters():
    rng = np.random.default_rng(1)
    enc = make_encoder("gmr", n_components="auto", max_components=7).fit([cluster_demo(rng) for _ in range(4)])
    assert 3 <= enc.n_components_ <= 4
    assert enc.log_likelihood_curve_.shape == (7,)


@pytest.mark.parametrize(("n_components", "max_pos_m", "max_ori_deg"), [(3, 0.016, 1.3), (8, 0.006, 0.25)])
def test_reproduces_analytic_demonstrations(n_components, max_pos_m, max_ori_deg):
    # same shape (lift), different start, goal, duration and turn: the offset blend accounts for those, so
    # what remains is the approximation error of a K-component mixture
    demos = [analytic_demo(start, goal, duration, 0.06, yaw) for start, goal, duration, _, yaw in DEMO_SPECS]
    enc = make_encoder("gmr", n_components=n_components).fit(demos)
    for demo in demos:
        out = enc.generate(demo.start, demo.goal, duration=demo.duration, dt=demo.t[1] - demo.t[0])
        assert len(out) == len(demo)
        assert rmse(out.position, demo.position) < max_pos_m
        assert np.sqrt(np.mean(angle_between_deg(out.quaternion, demo.quaternion) ** 2)) < max_ori_deg


def test_hits_new_start_and_goal_exactly(fitted):
    start = Pose([0.2, 0.1, 0.3], Rotation.from_euler("xz", [np.pi, 0.3]).as_quat())
    goal = Pose([0.6, -0.2, 0.02], Rotation.from_euler("xz", [np.pi, 1.2]).as_quat())
    out = fitted.generate(start, goal)
    np.testing.assert_allclose(out.position[0], start.position, atol=1e-12)
    np.testing.assert_allclose(out.position[-1], goal.position, atol=1e-12)
    assert angle_between_deg(out.quaternion[0], start.quaternion) < 1e-5
    assert angle_between_deg(out.quaternion[-1], goal.quaternion) < 1e-5
    assert np.all(np.linalg.norm(np.diff(out.position, axis=0), axis=1) < 0.02)   # no jumps on the way


def test_temporal_scale_rescales_duration_not_shape(fitted, demos):
    start, goal = demos[0].start, demos[0].goal
    base = fitted.generate(start, goal, dt=0.01)
    slow = fitted.generate(start, goal, dt=0.01, temporal_scale=2.0)
    assert base.duration == pytest.approx(fitted.mean_duration_)
    assert slow.duration == pytest.approx(2.0 * fitted.mean_duration_)
    assert fitted.generate(start, goal, duration=3.0, temporal_scale=0.5).duration == pytest.approx(1.5)
    np.testing.assert_allclose(np.diff(slow.t[:-1]), 0.01)
    same_phase = np.column_stack([np.interp(base.phase(), slow.phase(), slow.position[:, k]) for k in range(3)])
    np.testing.assert_allclose(same_phase, base.position, atol=1e-4)


@pytest.mark.parametrize("gamma", [0.49, 2.01, "fast", np.nan, True])
def test_temporal_scale_out_of_range_is_user_error(fitted, demos, gamma):
    with pytest.raises(UserError, match="temporal_scale"):
        fitted.generate(demos[0].start, demos[0].goal, temporal_scale=gamma)


def test_variance_is_the_conditional_covariance_diagonal(fitted, demos):
    out = fitted.generate(demos[0].start, demos[0].goal)
    _, cov = fitted.regress(out.phase())
    np.testing.assert_array_equal(out.variance, np.diagonal(cov, axis1=1, axis2=2))
    assert out.variance.shape == (len(out), 6) and np.all(out.variance >= 0)


def test_time_grid_is_uniform_and_ends_at_the_duration():
    t, phase = time_grid(1.05, 0.1)
    assert t[0] == 0.0 and t[-1] == 1.05 and phase[-1] == 1.0
    np.testing.assert_allclose(np.diff(t[:-1]), 0.1)
    assert len(time_grid(1.0, 0.1)[0]) == 11


@pytest.mark.parametrize("n_components", [3, "auto"])
def test_save_load_round_trip_gives_identical_output(tmp_path, demos, n_components):
    enc = make_encoder("gmr", n_components=n_components, max_components=4).fit(demos)
    enc.save(tmp_path / "gmr.zip")
    same = load_encoder(tmp_path / "gmr.zip")
    start, goal = Pose([0.25, 0.0, 0.2], demos[1].start.quaternion), demos[2].goal
    a, b = enc.generate(start, goal, temporal_scale=1.3), same.generate(start, goal, temporal_scale=1.3)
    for field in ("t", "position", "quaternion", "gripper", "variance"):
        np.testing.assert_array_equal(getattr(a, field), getattr(b, field))
    assert same.n_components_ == enc.n_components_


def test_fit_is_deterministic_for_a_seed(demos):
    a = make_encoder("gmr", seed=4).fit(demos)
    b = make_encoder("gmr", seed=4).fit(demos)
    np.testing.assert_array_equal(a.means_, b.means_)
    np.testing.assert_array_equal(a.covariances_, b.covariances_)


@pytest.mark.parametrize("params", [{"n_components": 0}, {"n_components": "many"}, {"n_components": 2.5},
                                    {"reg_covar": -1.0}, {"max_iter": 0}, {"tol": np.inf}, {"seed": -1},
                                    {"n_components": "auto", "max_components": 0}, {"n_components": 10_000}])
def test_invalid_hyperparameters_are_user_errors(demos, params):
    with pytest.raises(UserError):
        make_encoder("gmr", **params).fit(demos[:2])


def test_unknown_generate_parameter_is_user_error(fitted, demos):
    with pytest.raises(UserError, match="shape_scale"):
        fitted.generate(demos[0].start, demos[0].goal, shape_scale=(1, 1))


def descend_and_hold(start, goal, duration: float, n: int = 201) -> Trajectory:
    """A grasp-like demo: min-jerk descent to ``goal`` over 75% of the time, then a hold while the gripper
    closes (at 90% of the time)."""
    t = np.linspace(0.0, duration, n)
    s = minimum_jerk(np.clip(t / (0.75 * duration), 0.0, 1.0))
    position = np.asarray(start) + np.outer(s, np.subtract(goal, start))
    quaternion = np.tile(Rotation.from_euler("x", np.pi).as_quat(), (n, 1))
    return Trajectory(t, position, quaternion, np.where(t / duration < 0.9, 1.0, 0.0))


@pytest.mark.parametrize("k", [3, 6, 8])
def test_phase_initialised_mixture_keeps_the_hold_at_the_goal(k):
    rng = np.random.default_rng(3)
    demos = [descend_and_hold(rng.uniform([0.3, -0.1, 0.45], [0.4, 0.1, 0.55]),
                              rng.uniform([0.3, -0.1, 0.05], [0.4, 0.1, 0.06]), rng.uniform(8.0, 14.0))
             for _ in range(6)]
    start, goal = Pose([0.35, 0.0, 0.5], demos[0].quaternion[0]), Pose([0.42, -0.05, 0.055], demos[0].quaternion[0])
    rollout = make_encoder("gmr", n_components=k, init="phase").fit(demos).generate(start, goal)
    closing = np.argmax(rollout.gripper < 0.5)
    # the demonstrations hold still at their goal while the gripper closes: so must the rollout
    assert np.linalg.norm(rollout.position[closing] - goal.position) < 0.003
    assert rollout.position[:, 2].min() > goal.position[2] - 0.015


@pytest.mark.parametrize("name", ["gmr", "tpgmm"])
def test_the_shipped_pick_closes_the_gripper_at_the_grasp_pose(name):
    from pathlib import Path

    from skilldsl.skills.folder import load_skill

    skill = load_skill(Path(__file__).resolve().parents[1] / "skills" / "pick")
    demos = skill.demos()
    encoder = make_encoder(name, **skill.encoder_params(name)).fit(demos)
    start = Pose(demos[0].position[0], demos[0].quaternion[0])
    goal = Pose(demos[0].position[-1] + [0.05, -0.08, 0.0], demos[0].quaternion[-1])   # an unseen goal
    rollout = encoder.generate(start, goal)
    closing = np.argmax(rollout.gripper < 0.5)
    assert np.linalg.norm(rollout.position[closing] - goal.position) < 0.006


def test_phase_slices_start_components_in_phase_order():
    z = np.column_stack([np.linspace(0.0, 1.0, 300), np.sin(np.linspace(0.0, 3.0, 300))])
    start = _gaussian._phase_slices(z, 4, 1e-6)
    assert np.all(np.diff(start["means_init"][:, 0]) > 0) and start["weights_init"].sum() == pytest.approx(1.0)
    assert np.all(np.linalg.eigvalsh(start["precisions_init"]) > 0)


def test_unknown_init_is_a_user_error(demos):
    with pytest.raises(UserError, match="init"):
        make_encoder("gmr", init="random").fit(demos)


def test_the_goal_offset_is_complete_when_the_demonstrations_come_to_rest():
    rng = np.random.default_rng(4)
    demos = [descend_and_hold(rng.uniform([0.3, -0.1, 0.45], [0.4, 0.1, 0.55]),
                              rng.uniform([0.3, -0.1, 0.05], [0.4, 0.1, 0.06]), rng.uniform(8.0, 14.0))
             for _ in range(6)]
    encoder = make_encoder("gmr", n_components=6).fit(demos)
    # the descents end at 75% of each demonstration (within 5 mm a little earlier)
    assert 0.6 < encoder.rest_phase_ <= 0.76
    start = Pose([0.35, 0.0, 0.5], demos[0].quaternion[0])
    goal = Pose([0.55, -0.25, 0.055], demos[0].quaternion[0])        # 25-30 cm from every demonstrated goal
    rollout = encoder.generate(start, goal)
    low = rollout.position[:, 2] < goal.position[2] + 0.03
    assert np.linalg.norm(rollout.position[low, :2] - goal.position[:2], axis=1).max() < 0.005


def test_rest_phase_of_demonstrations_moving_at_constant_speed_to_the_end():
    t = np.linspace(0.0, 2.0, 101)
    position = np.column_stack([t * 0.1, np.zeros_like(t), np.zeros_like(t)])
    quaternion = np.tile([0.0, 0.0, 0.0, 1.0], (101, 1))
    demos = [Trajectory(t, position + [0.0, 0.01 * k, 0.0], quaternion, np.ones(101)) for k in range(3)]
    # 20 cm at constant speed: within 5 mm of the end for the last 5 / 200 of the phase
    assert make_encoder("gmr", n_components=2).fit(demos).rest_phase_ == pytest.approx(0.975, abs=0.006)
