"""The ``dmp`` encoder and its numerical core, against analytic demonstrations and independent solvers."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.spatial.transform import Rotation

from skilldsl.demos import Trajectory
from skilldsl.encoders import _dmp_core as core
from skilldsl.encoders import load_encoder, make_encoder
from skilldsl.encoders.dmp import DMP
from skilldsl.errors import UserError
from skilldsl.geometry import Pose, angle_between_deg

START = np.array([0.30, -0.05, 0.20])
GOAL = np.array([0.55, 0.10, 0.12])


def min_jerk(u: np.ndarray) -> np.ndarray:
    return 10 * u**3 - 15 * u**4 + 6 * u**5


def demo(start=START, goal=GOAL, duration: float = 2.0, lift: float = 0.06, turn_rad: float = 0.6,
         wave_y: float = 0.0, dt: float = 0.01) -> Trajectory:
    """Minimum-jerk motion with a smooth lift along z (and optionally a wave along y), and a minimum-jerk
    turn about z from a gripper-down orientation."""
    t = np.arange(0.0, duration + 1e-9, dt)
    u = t / t[-1]
    s = min_jerk(u)
    position = np.asarray(start) + np.outer(s, np.subtract(goal, start))
    position[:, 2] += lift * 64 * u**3 * (1 - u) ** 3
    position[:, 1] += wave_y * np.sin(2 * np.pi * s)
    rotation = Rotation.from_rotvec(np.outer(s, [0.0, 0.0, turn_rad])) * Rotation.from_euler("x", 180, degrees=True)
    return Trajectory(t, position, rotation.as_quat(), np.ones_like(t))


def on_grid(traj: Trajectory, t: np.ndarray) -> np.ndarray:
    """Positions of ``traj`` interpolated at times ``t``."""
    return np.column_stack([np.interp(t, traj.t, traj.position[:, k]) for k in range(3)])


def test_reproduces_analytic_demonstration():
    d = demo()
    traj = DMP().fit([d]).generate(d.start, d.goal, duration=d.duration, dt=0.01)  # the demo's own grid
    n = len(d)
    assert np.allclose(traj.t[:n], d.t)
    err = np.linalg.norm(traj.position[:n] - d.position, axis=1)
    assert err.max() < 5e-4
    assert np.sqrt(np.mean(err**2)) < 2.5e-4
    assert angle_between_deg(traj.quaternion[:n], d.quaternion).max() < 0.05


def test_stretched_duration_is_the_demonstration_slowed_down():
    d = demo()
    traj = DMP().fit([d]).generate(d.start, d.goal, duration=2 * d.duration, dt=0.01)
    err = np.linalg.norm(on_grid(traj, 2 * d.t) - d.position, axis=1)
    assert err.max() < 5e-4


@pytest.mark.parametrize("offset", [(0.1, 0.2, -0.05), (-0.2, 0.0, 0.1)])
def test_converges_to_new_goal_within_a_millimetre(offset):
    d = demo()
    enc = DMP().fit([d])
    goal = Pose(GOAL + np.array(offset), Rotation.from_euler("xz", [180, 50], degrees=True).as_quat())
    start = Pose(START + np.array([0.02, -0.03, 0.01]), d.start.quaternion)
    traj = enc.generate(start, goal, duration=1.5, dt=0.02)
    assert np.linalg.norm(traj.position[-1] - goal.position) < 1e-3
    assert angle_between_deg(traj.quaternion[-1], goal.quaternion) < 0.05
    assert np.allclose(traj.position[0], start.position, atol=1e-12)
    # integrated past tau until converged or the cap, never beyond
    assert 1.5 <= traj.t[-1] <= enc.max_duration_factor * 1.5 + 1e-9


def test_start_equal_to_goal_in_some_dimensions_stays_finite_and_correct():
    # y returns to its start (a wave), z never moves: g == x0 in both; Ijspeert's (g - x0) scaling would
    # divide by zero there
    d = demo(start=(0.3, 0.0, 0.2), goal=(0.6, 0.0, 0.2), lift=0.0, wave_y=0.05)
    enc = DMP().fit([d])
    assert np.all(np.isfinite(enc.weights_))
    traj = enc.generate(d.start, d.goal, duration=d.duration)
    assert np.abs(on_grid(traj, d.t) - d.position).max() < 1e-3
    assert np.abs(traj.position[:, 2] - 0.2).max() < 1e-9
    # the wave is kept in absolute units for a new goal that moves in y
    new_goal = Pose(d.goal.position + [0.0, 0.1, 0.0], d.goal.quaternion)
    moved = enc.generate(d.start, new_goal, duration=d.duration)
    assert np.linalg.norm(moved.position[-1] - new_goal.position) < 1e-3
    assert np.all(np.isfinite(moved.position))


def test_weights_start_and_goal_are_averaged_over_demonstrations():
    d1, d2 = demo(), demo(start=(0.28, 0.0, 0.25), goal=(0.5, 0.2, 0.1), duration=2.6, lift=0.03)
    both = DMP().fit([d1, d2])
    one, two = DMP().fit([d1]), DMP().fit([d2])
    # the position part does not depend on the reference orientation, which differs between the fits
    assert np.allclose(both.weights_[:, :3], (one.weights_[:, :3] + two.weights_[:, :3]) / 2, atol=1e-12)
    assert np.allclose(both.start_[:3], (d1.position[0] + d2.position[0]) / 2)
    assert np.allclose(both.goal_[:3], (d1.position[-1] + d2.position[-1]) / 2)
    assert both.weights_.shape == (100, 6)


def test_demonstrations_on_one_time_grid_are_fitted_as_one_batch_with_the_same_result():
    demos = [demo(), demo(goal=(0.5, 0.2, 0.1), lift=0.03), demo(start=(0.25, 0.0, 0.3), duration=2.5)]
    both = DMP().fit(demos)
    separate = [DMP().fit([d]).weights_[:, :3] for d in demos]
    assert np.allclose(both.weights_[:, :3], np.mean(separate, axis=0), atol=1e-12)
    t = np.linspace(0.0, 1.0, 51)
    states = np.random.default_rng(1).normal(size=(4, 51, 2))
    centres, widths = core.basis_functions(20, 1.0, 0.5)
    batch = core.fit_weights(t, states, 1.0, 25.0, 6.25, 1.0, centres, widths)
    single = [core.fit_weights(t, x, 1.0, 25.0, 6.25, 1.0, centres, widths) for x in states]
    assert batch.shape == (4, 20, 2) and np.allclose(batch, single, rtol=1e-12, atol=1e-12)


def test_save_load_round_trip_gives_identical_output(tmp_path):
    d = demo()
    enc = make_encoder("dmp", n_basis=40, alpha_z=30.0).fit([d, demo(duration=2.4)])
    enc.save(tmp_path / "dmp.model")
    loaded = load_encoder(tmp_path / "dmp.model")
    assert isinstance(loaded, DMP) and loaded.get_params() == enc.get_params()
    goal = Pose(GOAL + 0.05, d.goal.quaternion)
    a, b = enc.generate(d.start, goal, dt=0.01), loaded.generate(d.start, goal, dt=0.01)
    assert np.array_equal(a.t, b.t) and np.array_equal(a.position, b.position)
    assert np.array_equal(a.quaternion, b.quaternion) and np.array_equal(a.gripper, b.gripper)


def test_unknown_generate_parameter_is_a_user_error():
    d = demo()
    enc = DMP().fit([d])
    with pytest.raises(UserError, match="shape_scale"):
        enc.generate(d.start, d.goal, shape_scale=(1.0, 2.0))


@pytest.mark.parametrize("params", [{"n_basis": 0}, {"n_basis": 2.5}, {"alpha_z": -1.0}, {"alpha_z": "fast"},
                                    {"beta_z": float("nan")}, {"basis_overlap": 1.5},
                                    {"max_duration_factor": 0.5}, {"convergence_tol": 0}])
def test_invalid_hyperparameters_are_user_errors(params):
    with pytest.raises(UserError):
        DMP(**params).fit([demo()])


def test_integrator_matches_a_fine_ode_solution():
    tau, alpha_z, beta_z, dt = 1.5, 25.0, 6.25, 0.01
    centres, widths = core.basis_functions(30, 1.0, 0.5)
    weights = np.random.default_rng(0).normal(scale=20.0, size=(30, 2))
    x0, g = np.array([0.1, -0.3]), np.array([0.4, 0.2])
    t = np.arange(0.0, 3 * tau, dt)
    force = core.forcing(core.phase(t + dt / 2, tau, 1.0), weights, centres, widths)
    x, v = core.integrate(x0, g, force, tau, alpha_z, beta_z, dt)

    def rhs(time, y):
        f = core.forcing(core.phase(np.array([time]), tau, 1.0), weights, centres, widths)[0]
        return np.concatenate([y[2:] / tau, (alpha_z * (beta_z * (g - y[:2]) - y[2:]) + f) / tau])

    ref = solve_ivp(rhs, (0, t[-1]), np.concatenate([x0, [0.0, 0.0]]), t_eval=t, rtol=1e-10, atol=1e-12,
                    max_step=dt / 4).y.T
    scale = np.abs(x - g).max()
    assert np.abs(x - ref[:, :2]).max() < 1e-3 * scale
    assert np.abs(v - ref[:, 2:]).max() < 1e-3 * np.abs(ref[:, 2:]).max()
    # with no forcing term the discretisation is exact
    x_free, _ = core.integrate(x0, g, np.zeros_like(force), tau, alpha_z, beta_z, dt)
    omega = alpha_z / (2 * tau)  # critically damped: e(t) = e0 (1 + omega t) exp(-omega t)
    assert np.allclose(x_free, g + (x0 - g) * ((1 + omega * t) * np.exp(-omega * t))[:, None], atol=1e-12)


@pytest.mark.parametrize("tau", [0.005, 0.3])  # far shorter than dt, and a normal case
def test_integrator_follows_its_recursion_step_by_step_even_when_stiff(tau):
    dt, rng = 0.02, np.random.default_rng(2)
    force = rng.normal(size=(40, 3))
    x0, g = rng.normal(size=3), rng.normal(size=3)
    x, v = core.integrate(x0, g, force, tau, 25.0, 6.25, dt)
    phi, gamma = core.discretize(tau, 25.0, 6.25, dt)
    z = np.vstack([x0 - g, np.zeros(3)])
    for k in range(len(force)):
        assert np.allclose(x[k], g + z[0], atol=1e-9) and np.allclose(v[k], tau * z[1], atol=1e-9)
        z = phi @ z + gamma[:, None] * force[k]


def test_basis_functions_overlap_and_cover_the_phase():
    centres, widths = core.basis_functions(10, 2.0, 0.5)
    assert np.isclose(centres[0], 1.0) and np.isclose(centres[-1], np.exp(-2.0))
    assert np.allclose(np.exp(-widths[:-1] * np.diff(centres) ** 2), 0.5)
    psi = core.normalized_activations(np.array([1e-6, 0.5, 1.0]), centres, widths)
    assert np.allclose(psi.sum(axis=1), 1.0) and np.all(np.isfinite(psi))


@pytest.mark.parametrize("encoder", ["dmp", "rdmp"])
def test_rollout_keeps_to_the_requested_duration_on_noisy_demonstrations(encoder):
    # 0.5 mm of recording noise, as a real robot's TCP log has: the forcing term fitted on it never quite
    # vanishes, so a rollout waiting for 0.1 mm convergence would run on to the cap
    rng = np.random.default_rng(7)
    demos = []
    for k in range(3):
        d = demo(start=START + [0.01 * k, 0.0, 0.0], duration=2.0 + 0.1 * k)
        demos.append(Trajectory(d.t, d.position + rng.normal(0.0, 5e-4, d.position.shape), d.quaternion,
                                d.gripper))
    enc = make_encoder(encoder).fit(demos)
    for duration in (1.5, 2.0, 3.0):
        goal = Pose(GOAL + [0.0, 0.05, 0.0], demos[0].quaternion[-1])
        traj = enc.generate(Pose(START, demos[0].quaternion[0]), goal, duration=duration, dt=0.02)
        assert duration <= traj.t[-1] <= 1.1 * duration + 1e-9
        # the end error stays below the noise of the recorded goal
        assert np.linalg.norm(traj.position[-1] - goal.position) < 5e-4


def test_clean_rollout_ends_within_a_tenth_of_a_millimetre_by_the_cap():
    d = demo()
    traj = DMP().fit([d]).generate(d.start, d.goal, duration=d.duration, dt=0.02)
    assert traj.t[-1] <= 1.1 * d.duration + 1e-9
    assert np.linalg.norm(traj.position[-1] - d.goal.position) < 1e-4


@pytest.mark.parametrize("encoder", ["dmp", "rdmp"])
def test_noisy_demonstrations_of_8_to_12_s_reach_a_goal_moved_10_cm_within_a_millimetre(encoder):
    # six recordings at 100 Hz with 0.5 mm of noise, lasting 8-12 s (no multiple of the encoders' 20 ms step:
    # resampling leaves a short last step there, whose differentiated noise used to push rollouts 1-7 mm off)
    rng = np.random.default_rng(3)
    demos = []
    for duration in rng.uniform(8.0, 12.0, 6):
        d = demo(start=START + rng.normal(0.0, 0.01, 3), goal=GOAL + rng.normal(0.0, 0.01, 3), duration=duration)
        demos.append(Trajectory(d.t, d.position + rng.normal(0.0, 5e-4, d.position.shape), d.quaternion,
                                d.gripper))
    enc = make_encoder(encoder).fit(demos)
    start = np.mean([d.position[0] for d in demos], axis=0)
    taught = np.mean([d.position[-1] for d in demos], axis=0)
    for moved in ([0.0, 0.1, 0.0], [0.1, 0.0, 0.0], [0.0, 0.0, 0.1]):
        goal = Pose(taught + moved, demos[0].quaternion[-1])
        traj = enc.generate(Pose(start, demos[0].quaternion[0]), goal, dt=0.02)
        assert traj.t[-1] <= 1.1 * enc.mean_duration_ + 1e-9
        assert np.linalg.norm(traj.position[-1] - goal.position) < 1e-3
