"""The task-parameterised GMM encoder: frames, product of Gaussians, generalisation to moved frames."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation, Slerp

from skilldsl.demos import Trajectory
from skilldsl.encoders import _gaussian, load_encoder, make_encoder
from skilldsl.encoders.mixture import minimum_jerk
from skilldsl.encoders.tpgmm import TPGMMEncoder, frame_transform, to_frame
from skilldsl.errors import UserError
from skilldsl.geometry import Pose, angle_between_deg

DOWN = Rotation.from_euler("x", np.pi)
NOMINAL_START, NOMINAL_GOAL = np.array([0.3, 0.0, 0.2]), np.array([0.5, 0.2, 0.1])


def frame_skill(o_s, r_s: Rotation, o_g, r_g: Rotation, duration: float = 2.0, n: int = 101) -> Trajectory:
    """A motion whose shape lives in its frames: it leaves the start frame along the frame's x axis with a
    sideways bow, and approaches the goal frame from its -x side and from above; the orientation turns
    from the start frame's to the goal frame's (gripper down)."""
    s = np.linspace(0.0, 1.0, n)
    w = minimum_jerk(s)[:, None]
    leave = np.column_stack([0.2 * s, 0.1 * np.sin(np.pi * s), 0 * s])
    approach = np.column_stack([-0.2 * (1 - s), 0 * s, 0.1 * (1 - s)])
    position = (1 - w) * (o_s + r_s.apply(leave)) + w * (o_g + r_g.apply(approach))
    quaternion = Slerp([0.0, 1.0], Rotation.concatenate([r_s * DOWN, r_g * DOWN]))(s).as_quat()
    return Trajectory(s * duration, position, quaternion, np.ones(n))


def moved_skill(rotation: Rotation, translation) -> Trajectory:
    """The nominal skill with both frames moved by one rigid transform (expected output: the moved motion)."""
    return frame_skill(rotation.apply(NOMINAL_START) + translation, rotation,
                       rotation.apply(NOMINAL_GOAL) + translation, rotation * Rotation.from_euler("z", 0.2))


@pytest.fixture(scope="module")
def demos() -> list[Trajectory]:
    rng = np.random.default_rng(1)
    out = []
    for _ in range(6):
        yaw_s, yaw_g = rng.uniform(-0.3, 0.3, 2)
        out.append(frame_skill(NOMINAL_START + rng.uniform(-0.03, 0.03, 3), Rotation.from_euler("z", yaw_s),
                               NOMINAL_GOAL + rng.uniform(-0.03, 0.03, 3), Rotation.from_euler("z", yaw_g)))
    return out


@pytest.fixture(scope="module")
def fitted(demos) -> TPGMMEncoder:
    return make_encoder("tpgmm", n_components=5).fit(demos)


def rmse(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.sum((a - b) ** 2, axis=1))))


# --- frames and products --------------------------------------------------------------------------------
def test_frame_transform_is_orthogonal_and_inverts():
    rng = np.random.default_rng(0)
    pose = np.concatenate([rng.normal(size=3), Rotation.random(random_state=1).as_rotvec()])
    ref = Rotation.random(random_state=2).as_quat()
    a, b = frame_transform(pose, ref)
    np.testing.assert_allclose(a @ a.T, np.eye(6), atol=1e-12)
    x = rng.normal(size=(10, 6))
    np.testing.assert_allclose(to_frame(x, a, b) @ a.T + b, x, atol=1e-12)
    np.testing.assert_allclose(to_frame(pose[None], a, b), 0.0, atol=1e-12)
    # the position block is the frame's world rotation: a world point seen from the frame
    world = Pose.from_vector(pose, ref)
    point = rng.normal(size=3)
    np.testing.assert_allclose(to_frame(np.r_[point, 0, 0, 0][None], a, b)[0, :3],
                               world.inverse().compose(Pose(point)).position, atol=1e-12)


def test_gaussian_product_matches_information_form():
    mean, cov = _gaussian.gaussian_product(np.array([[[0.0]], [[2.0]]]), np.array([[[[1.0]]], [[[1.0]]]]))
    assert mean[0, 0] == pytest.approx(1.0) and cov[0, 0, 0] == pytest.approx(0.5)
    rng = np.random.default_rng(5)
    means = rng.normal(size=(3, 4, 6))
    covs = np.empty((3, 4, 6, 6))
    for f in range(3):
        for m in range(4):
            a = rng.normal(size=(6, 6))
            covs[f, m] = a @ a.T + 0.1 * np.eye(6)
    mean, cov = _gaussian.gaussian_product(means, covs)
    for m in range(4):
        precision = sum(np.linalg.inv(covs[f, m]) for f in range(3))
        expected_cov = np.linalg.inv(precision)
        expected_mean = expected_cov @ sum(np.linalg.solve(covs[f, m], means[f, m]) for f in range(3))
        np.testing.assert_allclose(cov[m], expected_cov, rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(mean[m], expected_mean, rtol=1e-9, atol=1e-12)
    np.testing.assert_array_equal(cov, np.swapaxes(cov, 1, 2))


def test_start_frame_is_confident_early_and_goal_frame_late(fitted, demos):
    ref = fitted.reference_quaternion_
    frames = [frame_transform(demos[0].start.as_vector(ref), ref), frame_transform(demos[0].goal.as_vector(ref), ref)]
    _, covs = fitted.frame_gaussians(np.array([0.0, 1.0]), frames)
    spread = np.trace(covs[:, :, :3, :3], axis1=2, axis2=3)          # (frame, phase) positional variance
    assert spread[0, 0] < spread[1, 0] and spread[1, 1] < spread[0, 1]


def test_positions_are_the_product_of_the_frames_position_only_gaussians(fitted, demos):
    """The product is taken per block: the positions equal the product of each frame's GMR of the positions
    alone (the marginal over [phase, position in frame j], mapped by the frame's rotation and origin)."""
    ref = fitted.reference_quaternion_
    start, goal = demos[1].start.as_vector(ref), demos[4].goal.as_vector(ref)
    phase = np.linspace(0.0, 1.0, 41)
    means, covs = [], []
    for j, pose in enumerate((start, goal)):
        rotation = (Rotation.from_quat(ref) * Rotation.from_rotvec(pose[3:])).as_matrix()
        mu, cov = _gaussian.marginal(fitted.means_, fitted.covariances_, [0, 1 + 6 * j, 2 + 6 * j, 3 + 6 * j])
        local_mean, local_cov = _gaussian.condition(fitted.weights_, mu, cov, phase.reshape(-1, 1))
        means.append(local_mean @ rotation.T + pose[:3])
        covs.append(rotation @ local_cov @ rotation.T)
    expected, _ = _gaussian.gaussian_product(np.stack(means), np.stack(covs))
    mean, cov = fitted.regress(phase, start, goal)
    np.testing.assert_allclose(mean[:, :3], expected, atol=1e-9)
    assert np.all(cov[:, :3, 3:] == 0) and np.all(cov[:, 3:, :3] == 0)


@pytest.fixture(scope="module")
def shipped_pick():
    """tpgmm trained on the shipped PICK's demonstrations with its settings (skills/pick/skill.yaml)."""
    from skilldsl.skills.folder import Skill

    skill = Skill.load(Path(__file__).resolve().parents[1] / "skills" / "pick")
    return skill, make_encoder("tpgmm", n_components=6, reg_covar=1e-4).fit(skill.demos())


@pytest.mark.parametrize("axis", [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [-1.0, 1.0, 0.0]])
def test_a_goal_tilted_as_perception_may_see_it_moves_the_path_no_more_than_its_lever_arm(shipped_pick, axis):
    """The shipped PICK's demonstrations never tilt the gripper. A goal seen 1 degree tilted turns the goal
    frame's positions by 1 degree about the goal, so the path may move by up to 1 degree times its distance
    from the goal. (With the frames' position-rotation covariances in the product it moved 6-11 cm for 1
    degree from the campaign's starts, 10-20 times that.)"""
    skill, encoder = shipped_pick
    demo = skill.demos()[0]
    tilted = demo.goal.rotated(axis, np.radians(1.0), frame="world")
    path, moved = (encoder.generate(demo.start, goal, skill.duration, skill.dt).position
                   for goal in (demo.goal, tilted))
    lever = np.linalg.norm(path - demo.goal.position, axis=1)
    assert np.all(np.linalg.norm(moved - path, axis=1) <= np.radians(1.0) * lever + 1e-4)


# --- encoder --------------------------------------------------------------------------------------------
def test_reproduces_demonstrations(fitted, demos):
    for demo in demos:
        out = fitted.generate(demo.start, demo.goal, duration=demo.duration, dt=demo.t[1] - demo.t[0])
        assert len(out) == len(demo)
        assert rmse(out.position, demo.position) < 0.015                                   # m
        assert angle_between_deg(out.quaternion, demo.quaternion).max() < 5.0           # deg


@pytest.mark.parametrize(("axis", "angle"), [("z", np.pi / 2), ("z", -2.5), ("x", 0.8)])
def test_generalises_to_moved_frames_better_than_gmr(fitted, demos, axis, angle):
    gmr = make_encoder("gmr", n_components=5).fit(demos)
    nominal, moved = moved_skill(Rotation.identity(), np.zeros(3)), moved_skill(
        Rotation.from_euler(axis, angle), np.array([0.1, -0.2, 0.05]))
    errors = {}
    for name, enc in (("tpgmm", fitted), ("gmr", gmr)):
        errors[name] = [rmse(enc.generate(t.start, t.goal).position, t.position) for t in (nominal, moved)]
    tp_nominal, tp_moved = errors["tpgmm"]
    assert tp_moved < 0.01 and tp_moved < 0.4 * errors["gmr"][1]
    assert abs(tp_moved - tp_nominal) < 1e-3          # the frames carry the motion along (invariance)


def test_hits_start_and_goal_exactly_and_closely_without_correction(fitted, demos):
    target = moved_skill(Rotation.from_euler("z", 1.0), np.array([0.05, 0.1, 0.0]))
    out = fitted.generate(target.start, target.goal)
    np.testing.assert_allclose(out.position[[0, -1]], target.position[[0, -1]], atol=1e-12)
    assert angle_between_deg(out.quaternion[[0, -1]], target.quaternion[[0, -1]]).max() < 1e-5
    raw = make_encoder("tpgmm", n_components=5, exact_endpoints=False).fit(demos).generate(target.start, target.goal)
    assert 0 < np.linalg.norm(raw.position[0] - target.position[0]) < 0.02
    assert 0 < np.linalg.norm(raw.position[-1] - target.position[-1]) < 0.02


def test_covariances_are_symmetric_psd_and_variance_is_their_diagonal(fitted, demos):
    ref = fitted.reference_quaternion_
    start, goal = demos[1].start, demos[2].goal
    out = fitted.generate(start, goal)
    _, cov = fitted.regress(out.phase(), start.as_vector(ref), goal.as_vector(ref))
    np.testing.assert_array_equal(cov, np.swapaxes(cov, 1, 2))
    assert np.linalg.eigvalsh(cov).min() > 0
    np.testing.assert_array_equal(out.variance, np.diagonal(cov, axis1=1, axis2=2))


def test_temporal_scale(fitted, demos):
    assert fitted.generate(demos[0].start, demos[0].goal, temporal_scale=0.5).duration == pytest.approx(
        0.5 * fitted.mean_duration_)
    with pytest.raises(UserError, match="temporal_scale"):
        fitted.generate(demos[0].start, demos[0].goal, temporal_scale=2.5)


def test_save_load_round_trip_gives_identical_output(tmp_path, fitted, demos):
    fitted.save(tmp_path / "tpgmm.zip")
    same = load_encoder(tmp_path / "tpgmm.zip")
    target = moved_skill(Rotation.from_euler("z", 0.7), np.array([0.0, 0.1, 0.0]))
    a, b = fitted.generate(target.start, target.goal, dt=0.01), same.generate(target.start, target.goal, dt=0.01)
    for field in ("t", "position", "quaternion", "gripper", "variance"):
        np.testing.assert_array_equal(getattr(a, field), getattr(b, field))
    assert isinstance(same, TPGMMEncoder) and same.get_params() == fitted.get_params()


@pytest.mark.parametrize("params", [{"exact_endpoints": "yes"}, {"n_components": 0}, {"n_components": "best"},
                                    {"reg_covar": -1e-3}])
def test_invalid_hyperparameters_are_user_errors(demos, params):
    with pytest.raises(UserError):
        make_encoder("tpgmm", **params).fit(demos[:2])


def test_auto_components(demos):
    enc = make_encoder("tpgmm", n_components="auto", max_components=5).fit(demos)
    assert 1 <= enc.n_components_ <= 5 and enc.log_likelihood_curve_.shape == (5,)
    assert np.all(np.isfinite(enc.generate(demos[0].start, demos[0].goal).position))
