"""Goal-conditioned behavioural cloning: training data, determinism, rollout, reproduction, persistence."""

import io
import subprocess
import sys

import numpy as np
import pytest
from analytic_demos import make_demos

from skilldsl.demos import preprocess, to_state
from skilldsl.encoders import load_encoder, make_encoder
from skilldsl.encoders.gcbc import GCBC
from skilldsl.encoders.gcbc_data import training_pairs
from skilldsl.errors import UserError
from skilldsl.evaluation.metrics import hausdorff, rmse_orientation_deg, rmse_position
from skilldsl.geometry import Pose

FAST = {"epochs": 300, "hidden": (64, 64, 64, 32), "verbose": False}


@pytest.fixture(scope="module")
def demos():
    return make_demos(3)


@pytest.fixture(scope="module")
def fitted(demos):
    return make_encoder("gcbc", **FAST).fit(demos)


def test_defaults_are_the_studys_network_and_optimiser():
    params = GCBC().get_params()
    assert params["hidden"] == (128, 128, 128, 64)
    assert (params["learning_rate"], params["batch_size"], params["weight_decay"]) == (1e-3, 128, 0.0)
    assert params["activation"] == "relu"


def test_training_pairs_are_state_goal_and_one_step_delta():
    rng = np.random.default_rng(0)
    states = [rng.normal(size=(7, 6)), rng.normal(size=(5, 6))]
    inputs, outputs = training_pairs(states)
    assert inputs.shape == (10, 12) and outputs.shape == (10, 6)
    np.testing.assert_array_equal(inputs[:6, :6], states[0][:-1])
    np.testing.assert_array_equal(inputs[:6, 6:], np.tile(states[0][-1], (6, 1)))
    np.testing.assert_array_equal(inputs[6:, 6:], np.tile(states[1][-1], (4, 1)))
    np.testing.assert_allclose(inputs[:, :6] + outputs, np.vstack([states[0][1:], states[1][1:]]))


def test_normalisation_statistics_are_those_of_the_training_data(demos):
    # without corrective copies the training data are the demonstrated pairs along the path (at equal path
    # steps), the state relative to the goal
    fitted = make_encoder("gcbc", **{**FAST, "epochs": 5, "corrective_copies": 0}).fit(demos)
    states = fitted._paths([to_state(preprocess(d), fitted.reference_quaternion_) for d in demos])
    inputs, outputs = training_pairs(states)
    np.testing.assert_allclose(fitted.input_mean_, (inputs[:, :6] - inputs[:, 6:]).mean(axis=0))
    np.testing.assert_allclose(fitted.output_mean_, outputs.mean(axis=0))
    moving = outputs.std(axis=0) > 1e-9
    np.testing.assert_allclose(fitted.output_std_[moving], outputs.std(axis=0)[moving])


def test_training_reduces_the_loss(fitted):
    assert fitted.loss_history_.shape == (300,)
    # the corrective copies' targets carry noise the network cannot predict: the loss levels off higher
    assert fitted.loss_history_[-1] < 0.1 * fitted.loss_history_[0]


def test_training_is_deterministic_for_a_seed_and_restores_torch_settings(demos):
    import torch

    threads, deterministic = torch.get_num_threads(), torch.are_deterministic_algorithms_enabled()
    a = make_encoder("gcbc", epochs=15, hidden=(16, 16), verbose=False, seed=3).fit(demos)
    torch.manual_seed(12345)  # the global RNG must not matter
    b = make_encoder("gcbc", epochs=15, hidden=(16, 16), verbose=False, seed=3).fit(demos)
    c = make_encoder("gcbc", epochs=15, hidden=(16, 16), verbose=False, seed=4).fit(demos)
    for wa, wb in zip(a.weights_, b.weights_, strict=True):
        np.testing.assert_array_equal(wa, wb)
    assert not np.array_equal(a.weights_[0], c.weights_[0])
    assert (torch.get_num_threads(), torch.are_deterministic_algorithms_enabled()) == (threads, deterministic)


def test_reproduces_each_demonstration_from_its_start_and_goal(fitted, demos):
    for demo in demos:
        generated = fitted.generate(demo.start, demo.goal, duration=demo.duration)
        assert generated.t[-1] == pytest.approx(demo.duration)
        end_error = np.linalg.norm(generated.position[-1] - demo.position[-1])
        assert end_error < 3e-3
        # the corrective flow rounds the path a little: within 1 cm (the study's plain GCBC: 6 mm here)
        assert hausdorff(demo, generated) < 1e-2
        assert rmse_position(demo, generated) < 0.03
        assert rmse_orientation_deg(demo, generated) < 3.0
        # gripper profile by phase: open at the start, closed at the end like the demonstrations
        assert generated.gripper[0] == pytest.approx(1.0) and generated.gripper[-1] < 0.05


def test_rollout_stops_within_tolerance_before_the_horizon(fitted, demos):
    ref = fitted.reference_quaternion_
    start, goal = demos[0].start.as_vector(ref), demos[0].goal.as_vector(ref)
    states, converged = fitted.rollout(start, goal)
    assert converged
    assert np.linalg.norm(states[-1, :3] - goal[:3]) <= fitted.position_tolerance
    assert np.degrees(np.linalg.norm(states[-1, 3:] - goal[3:])) <= fitted.orientation_tolerance_deg
    assert fitted.min_phase * fitted.expected_steps_ <= len(states) - 1 < fitted.horizon_steps_
    np.testing.assert_array_equal(states[0], start)


def test_unreachable_tolerance_runs_to_the_horizon_or_is_trimmed_at_the_closest_state(fitted, demos):
    ref = fitted.reference_quaternion_
    start, goal = demos[0].start.as_vector(ref), demos[0].goal.as_vector(ref)
    # without the attractor (which converges to any tolerance) and the trimming: the network's own rollout
    plain = GCBC(**{**fitted.get_params(), "position_tolerance": 1e-9, "trim_to_closest": False,
                    "attractor_radius": 0.0})
    plain._restore_learned_state(fitted._learned_state())
    states, converged = plain.rollout(start, goal)
    assert not converged and len(states) == plain.horizon_steps_ + 1
    trimmed = GCBC(**{**plain.get_params(), "trim_to_closest": True})
    trimmed._restore_learned_state(fitted._learned_state())
    cut, _ = trimmed.rollout(start, goal)
    np.testing.assert_array_equal(cut, states[:len(cut)])
    distances = np.linalg.norm(states[:, :3] - goal[:3], axis=1)
    assert distances[len(cut) - 1] == pytest.approx(distances[int(np.ceil(0.5 * plain.expected_steps_)):].min())


def test_generation_timing_follows_duration_and_dt(fitted, demos):
    natural = fitted.generate(demos[0].start, demos[0].goal)
    assert np.allclose(np.diff(natural.t)[:-1], 0.02)
    slow = fitted.generate(demos[0].start, demos[0].goal, duration=5.0, dt=0.05)
    assert slow.t[-1] == pytest.approx(5.0) and np.allclose(np.diff(slow.t)[:-1], 0.05)
    # the same rollout whatever the timing: equal end points, equal positions at equal phases (up to the
    # linear interpolation of two different samplings of the same polyline)
    np.testing.assert_allclose(slow.position[-1], natural.position[-1], atol=1e-12)
    assert rmse_position(natural, slow) < 5e-4


def test_reaches_a_goal_between_the_demonstrated_ones(fitted, demos):
    start = Pose((demos[0].start.position + demos[1].start.position) / 2, demos[0].start.quaternion)
    goal = Pose((demos[0].goal.position + demos[1].goal.position) / 2, demos[0].goal.quaternion)
    generated = fitted.generate(start, goal)
    position_error, angle_error = generated.goal.distance_to(goal)
    assert position_error < 0.01 and angle_error < 3.0


def test_save_load_round_trip_gives_identical_output_without_torch(fitted, demos, tmp_path):
    path = tmp_path / "gcbc.npz"
    fitted.save(path)
    loaded = load_encoder(path)
    assert isinstance(loaded, GCBC) and loaded.get_params()["hidden"] == [64, 64, 64, 32]
    a = fitted.generate(demos[1].start, demos[1].goal, duration=2.0)
    b = loaded.generate(demos[1].start, demos[1].goal, duration=2.0)
    np.testing.assert_array_equal(a.position, b.position)
    np.testing.assert_array_equal(a.quaternion, b.quaternion)
    np.testing.assert_array_equal(a.gripper, b.gripper)
    code = ("import sys; from skilldsl.encoders import load_encoder; e = load_encoder(sys.argv[1]); "
            "from skilldsl.geometry import Pose; e.generate(Pose((0.3, -0.1, 0.2), (1, 0, 0, 0)), "
            "Pose((0.45, 0.1, 0.05), (1, 0, 0, 0))); print('torch' in sys.modules)")
    result = subprocess.run([sys.executable, "-c", code, str(path)], capture_output=True, text=True, timeout=60)
    assert result.stdout.strip() == "False", result.stderr


def test_a_model_with_inconsistent_layers_is_rejected(fitted, tmp_path):
    from skilldsl.errors import ModelError

    broken = GCBC(**{**fitted.get_params(), "hidden": (64, 64, 64, 16)})
    for name in ("reference_quaternion_", *GCBC._learned, "gripper_profile_", "mean_duration_",
                 "weights_", "biases_"):
        setattr(broken, name, getattr(fitted, name))
    broken.save(tmp_path / "broken.npz")
    with pytest.raises(ModelError, match="layer"):
        load_encoder(tmp_path / "broken.npz")


@pytest.mark.parametrize("bad", [{"activation": "sigmoid"}, {"hidden": (0, 4)}, {"epochs": 0},
                                 {"position_tolerance": 0.0}, {"horizon_factor": 0.5}])
def test_invalid_hyperparameters_are_rejected_at_fit(bad, demos):
    with pytest.raises(UserError, match="encoder 'gcbc': "):
        make_encoder("gcbc", **{**FAST, **bad}).fit(demos[:1])


def test_tanh_activation_trains_and_generates(demos):
    enc = make_encoder("gcbc", epochs=100, hidden=(32, 32), activation="tanh", verbose=False).fit(demos[:1])
    generated = enc.generate(demos[0].start, demos[0].goal)
    assert np.all(np.isfinite(generated.position))
    assert np.linalg.norm(generated.position[-1] - demos[0].position[-1]) < 0.02


class _Terminal(io.StringIO):
    def isatty(self):
        return True


@pytest.mark.parametrize("verbose", [True, False])
def test_training_progress_goes_to_a_terminal_stderr_only_when_verbose(demos, monkeypatch, verbose):
    terminal = _Terminal()
    monkeypatch.setattr(sys, "stderr", terminal)
    make_encoder("gcbc", epochs=20, hidden=(8,), verbose=verbose).fit(demos[:1])
    assert ("gcbc training" in terminal.getvalue()) == verbose


def test_corrective_pairs_pull_perturbed_states_back_by_the_gain():
    from skilldsl.encoders.gcbc_data import corrective_pairs

    rng = np.random.default_rng(0)
    inputs, outputs = rng.normal(size=(20, 12)), rng.normal(size=(20, 6))
    augmented_in, augmented_out = corrective_pairs(inputs, outputs, (0.01, 0.1), 3, 0.25, 0.5,
                                                   np.random.default_rng(1))
    assert augmented_in.shape == (20 * 7, 12) and augmented_out.shape == (20 * 7, 6)
    np.testing.assert_array_equal(augmented_in[:20], inputs)
    for copy in range(1, 7):
        block = slice(20 * copy, 20 * (copy + 1))
        noise = augmented_in[block, :6] - inputs[:, :6]
        np.testing.assert_array_equal(augmented_in[block, 6:], inputs[:, 6:])   # the goal is never perturbed
        np.testing.assert_allclose(augmented_out[block], outputs - 0.25 * noise)
    position_spread = [np.std(augmented_in[20 * c:20 * (c + 1), :3] - inputs[:, :3]) for c in (1, 4)]
    assert position_spread[0] < 0.03 < position_spread[1]                     # the two scales, 1 cm and 10 cm


@pytest.mark.parametrize("offset", [(0.1, 0.0, 0.0), (0.0, 0.1, 0.0), (0.0, -0.07, 0.07)])
def test_reaches_a_goal_moved_by_ten_centimetres(offset):
    # trained on four demonstrations, tested from the fifth's start with its goal moved by 10 cm
    demos = make_demos(5)
    encoder = make_encoder("gcbc", epochs=60, hidden=(64, 64, 64, 32), verbose=False).fit(demos[:4])
    held_out = demos[4]
    goal = Pose(held_out.position[-1] + np.array(offset), held_out.quaternion[-1])
    trajectory = encoder.generate(Pose(held_out.position[0], held_out.quaternion[0]), goal)
    assert np.linalg.norm(trajectory.position[-1] - goal.position) < 0.05


def test_the_studys_plain_gcbc_misses_a_moved_goal():
    # the independent expectation behind the departures: the study's GCBC (inputs (s_t, g), time steps, no
    # attractor, no corrective copies) trained alike misses the same goal by far more than 5 cm
    demos = make_demos(5)
    plain = make_encoder("gcbc", epochs=60, hidden=(64, 64, 64, 32), verbose=False, goal_relative=False,
                         path_step=0.0, attractor_radius=0.0, corrective_copies=0).fit(demos[:4])
    held_out = demos[4]
    goal = Pose(held_out.position[-1] + np.array([0.0, 0.1, 0.0]), held_out.quaternion[-1])
    trajectory = plain.generate(Pose(held_out.position[0], held_out.quaternion[0]), goal)
    assert np.linalg.norm(trajectory.position[-1] - goal.position) > 0.05


def test_the_path_is_resampled_at_equal_steps_without_its_holds():
    from skilldsl.encoders.gcbc_data import arc_length_path

    # 10 cm along x, a hold of 30 samples, then 5 cm along y and a 0.2 rad turn (counted as 2 cm)
    along_x = np.column_stack([np.linspace(0, 0.1, 50), np.zeros((50, 5))])
    hold = np.repeat(along_x[-1:], 30, axis=0)
    along_y = np.column_stack([np.full(40, 0.1), np.linspace(0, 0.05, 40), np.zeros((40, 3)),
                               np.linspace(0, 0.2, 40)])
    path = arc_length_path(np.vstack([along_x, hold, along_y]), 0.003)
    np.testing.assert_array_equal(path[0], along_x[0])
    np.testing.assert_allclose(path[-1], along_y[-1])
    steps = np.hypot(np.linalg.norm(np.diff(path[:, :3], axis=0), axis=1),
                     0.1 * np.linalg.norm(np.diff(path[:, 3:], axis=0), axis=1))
    length = 0.1 + np.hypot(0.05, 0.02)
    assert len(path) - 1 == round(length / 0.003)
    # equal steps (a corner cuts one chord short), the last one between half and one and a half steps
    assert np.all(np.abs(steps[:-1] - 0.003) < 1e-3) and np.median(steps[:-1]) == pytest.approx(0.003)
    assert 0.0015 <= steps[-1] <= 0.0045


def test_retiming_the_path_by_the_demonstrated_progress_gives_the_demonstration_back(demos):
    from skilldsl.encoders.gcbc_data import arc_length_path
    from skilldsl.encoders.gcbc_timing import mean_progress_profile, retime

    demo = preprocess(demos[0])
    state = to_state(demo, demo.quaternion[0])
    profile = mean_progress_profile([state])
    again = retime(arc_length_path(state, 0.003), profile, demo.t)
    # the profile is sampled at 101 phases and the path at 3 mm: both cost a little
    assert np.max(np.linalg.norm(again[:, :3] - state[:, :3], axis=1)) < 3e-3


def test_the_attractor_makes_the_goal_attracting_whatever_the_network_says(fitted, demos):
    # a network that always pushes 1 mm along +x: alone it walks away; blended into the attractor within
    # 3 cm of the goal, every rollout from 2 cm away converges (a contraction near the goal)
    pushing = GCBC(**{**fitted.get_params(), "min_phase": 0.0})
    pushing._restore_learned_state(fitted._learned_state())
    pushing.weights_[-1] = np.zeros_like(pushing.weights_[-1])
    pushing.biases_[-1] = np.zeros_like(pushing.biases_[-1])
    pushing.output_mean_ = np.array([1e-3, 0, 0, 0, 0, 0])
    goal = demos[0].goal.as_vector(fitted.reference_quaternion_)
    for direction in np.vstack([np.eye(6)[:3], -np.eye(6)[:3]]):
        states, converged = pushing.rollout(goal + 0.02 * direction, goal)
        assert converged and np.linalg.norm(states[-1, :3] - goal[:3]) <= pushing.position_tolerance
    without = GCBC(**{**pushing.get_params(), "attractor_radius": 0.0})
    without._restore_learned_state(pushing._learned_state())
    without.weights_, without.biases_ = pushing.weights_, pushing.biases_
    states, converged = without.rollout(goal + [0.02, 0, 0, 0, 0, 0], goal)
    assert not converged


def test_hindsight_pairs_take_later_states_as_goals():
    from skilldsl.encoders.gcbc_data import hindsight_pairs

    state = np.column_stack([np.arange(10.0), np.zeros((10, 5))])
    inputs, outputs = hindsight_pairs([state], 3, 0.5, np.random.default_rng(0))
    goals = inputs[:, 6]
    assert len(inputs) == len(outputs) > 0 and np.all(goals >= 5) and np.all(inputs[:, 0] < goals)
    np.testing.assert_array_equal(outputs[:, 0], np.ones(len(outputs)))
    empty = hindsight_pairs([state], 0, 0.5, np.random.default_rng(0))
    assert empty[0].shape == (0, 12) and empty[1].shape == (0, 6)


def test_a_model_without_the_time_law_is_refused(fitted, tmp_path):
    # gcbc models written before the path steps and the time law lack progress_profile_: retrain them
    from skilldsl.encoders.base import FORMAT, FORMAT_VERSION
    from skilldsl.errors import ModelError
    from skilldsl.files.archive import read_archive, write_archive

    fitted.save(tmp_path / "new.npz")
    meta, arrays = read_archive(tmp_path / "new.npz", FORMAT, FORMAT_VERSION)
    del arrays["progress_profile_"]
    write_archive(tmp_path / "old.npz", meta, arrays)
    with pytest.raises(ModelError, match="progress_profile_"):
        load_encoder(tmp_path / "old.npz")
