"""Goal-conditioned behavioural cloning (GCBC): an MLP policy (state, goal) -> one-step state delta.

Section III-C of the comparative study: every preprocessed demonstration gives triplets (s_t, g, a_t) with
s_t the 6-D state [x, y, z, rx, ry, rz], g the demonstration's final state and a_t = s_t+1 - s_t. Inputs
and outputs are z-scored per column (eq. 5; the statistics are stored with the model) and an MLP (hidden
128/128/128/64, ReLU, Table I) is trained on the MSE with Adam. Generation rolls the policy out from the
start with the goal fixed until the state is within tolerance of the goal or a horizon is hit::

    enc = make_encoder("gcbc", epochs=150, seed=0).fit(demos)
    traj = enc.generate(start, goal)

With the study's inputs and data the policy missed a goal moved by 10 cm by up to half a metre (the rollout
leaves the few demonstrated states and its errors compound) and stalled where the demonstrations stand
still. Departures that make it generalise, each a hyperparameter (the module docstrings of
:mod:`~skilldsl.encoders.gcbc_data` and :mod:`~skilldsl.encoders.gcbc_timing` say more):

* ``goal_relative``: the network sees the state relative to the goal, e = s_t - g, instead of (s_t, g);
* ``path_step``: the policy steps along the path, not in time: each demonstration is resampled at equal
  path lengths (a radian counted as 10 cm), which removes its holds and slow stretches (a state-only policy
  cannot wait, and learns fixed points there); the rollout's path is then retimed so that its progress at
  each phase is the demonstrations' mean progress, and the gripper follows the phase;
* an explicit goal attractor: within ``attractor_radius`` of the goal the network's step is blended into
  the attractor's, a = w n(e) - (1 - w) ``attractor_rate`` e with w = (|e| / radius)^2, so near the goal the
  attractor dominates and the rollout converges to the goal by construction;
* goal relabelling (``hindsight_goals``): later states of a demonstration are goals too;
* corrective copies (DART): perturbed states whose targets pull back towards the demonstrated state.

``goal_relative: false``, ``path_step: 0``, ``attractor_radius: 0``, ``corrective_copies: 0`` and
``epochs: 4000`` give the study's GCBC.

Training uses torch (imported only inside :meth:`GCBC._train`) and is deterministic for a given ``seed`` on
CPU. The rollout is a plain numpy forward pass over the stored weights, so loading and generating need no
torch and a loaded model gives exactly the same output.
"""

from __future__ import annotations

import sys

import numpy as np

from skilldsl.demos import DEFAULT_DT
from skilldsl.encoders.base import Encoder, Rollout, register_encoder
from skilldsl.encoders.gcbc_data import arc_length_path, corrective_pairs, hindsight_pairs, training_pairs
from skilldsl.encoders.gcbc_timing import mean_progress_profile, pose_distance, retime, sample_times
from skilldsl.errors import UserError

#: floor of the input z-score scale [m or rad]: an input (nearly) constant in the demonstrations, e.g. a goal
#: orientation shared by all of them, must not turn a small new deviation into a huge network input
INPUT_STD_FLOOR = 1e-3
#: floor of the output scale: a constant output column (e.g. no rotation about x) is predicted as its mean
OUTPUT_STD_FLOOR = 1e-12


@register_encoder
class GCBC(Encoder):
    """Goal-conditioned behavioural cloning.

    Hyperparameters (network and optimiser from Table I of the comparative study):

    - ``hidden``: sizes of the hidden layers; ``activation``: ``"relu"`` or ``"tanh"``.
    - ``learning_rate`` (Adam), ``epochs``, ``batch_size``, ``weight_decay``, ``seed`` (initialisation,
      shuffling and the data augmentations).
    - ``position_tolerance`` [m] and ``orientation_tolerance_deg`` [deg]: the rollout stops when both are met,
      but not before ``min_phase`` of the expected number of steps (so motions whose start is near their goal
      are not cut short); ``horizon_factor``: the rollout never exceeds this many times the longest
      demonstration's number of (moving) steps. With ``trim_to_closest`` a rollout that never meets the
      tolerance is cut at its sample closest to the goal (in units of the tolerances) instead of wandering on
      to the horizon; set it to False for the plain rollout of the study.
    - ``goal_relative``, ``path_step`` [m], ``attractor_rate`` (per step), ``attractor_radius`` [m],
      ``hindsight_goals`` (relabelled goals per demonstration, drawn from ``hindsight_min_fraction`` of its
      length on), ``corrective_noise`` [m], ``corrective_copies``, ``corrective_gain``,
      ``rotation_noise_per_m``: the departures from the study (module docstring).
    - ``verbose``: a tqdm progress bar on stderr during training (shown only when stderr is a terminal).
    """

    name = "gcbc"
    _learned = ("input_mean_", "input_std_", "output_mean_", "output_std_", "expected_steps_", "horizon_steps_",
                "loss_history_", "progress_profile_")

    def __init__(self, hidden=(128, 128, 128, 64), activation: str = "relu", learning_rate: float = 1e-3,
                 epochs: int = 150, batch_size: int = 128, weight_decay: float = 0.0, seed: int = 0,
                 position_tolerance: float = 0.002, orientation_tolerance_deg: float = 1.0,
                 horizon_factor: float = 3.0, min_phase: float = 0.5, trim_to_closest: bool = True,
                 goal_relative: bool = True, path_step: float = 0.003, attractor_rate: float = 0.1,
                 attractor_radius: float = 0.03, hindsight_goals: int = 0, hindsight_min_fraction: float = 0.5,
                 corrective_noise=(0.01, 0.04, 0.1), corrective_copies: int = 2, corrective_gain: float = 0.06,
                 rotation_noise_per_m: float = 0.5, verbose: bool = True,
                 dt: float = DEFAULT_DT, smoothing_s: float = 0.0):
        super().__init__(dt=dt, smoothing_s=smoothing_s)
        self.hidden = hidden
        self.activation = activation
        self.learning_rate = learning_rate
        self.epochs = epochs
        self.batch_size = batch_size
        self.weight_decay = weight_decay
        self.seed = seed
        self.position_tolerance = position_tolerance
        self.orientation_tolerance_deg = orientation_tolerance_deg
        self.horizon_factor = horizon_factor
        self.min_phase = min_phase
        self.trim_to_closest = trim_to_closest
        self.goal_relative = goal_relative
        self.path_step = path_step
        self.attractor_rate = attractor_rate
        self.attractor_radius = attractor_radius
        self.hindsight_goals = hindsight_goals
        self.hindsight_min_fraction = hindsight_min_fraction
        self.corrective_noise = corrective_noise
        self.corrective_copies = corrective_copies
        self.corrective_gain = corrective_gain
        self.rotation_noise_per_m = rotation_noise_per_m
        self.verbose = verbose

    # --- training -----------------------------------------------------------------------------------------
    def _fit(self, states: list[np.ndarray], demos) -> None:
        paths = self._paths(states)
        inputs, deltas = self._training_data(paths)
        features = self._features(inputs)
        self.input_mean_, self.input_std_ = _zscore_stats(features, INPUT_STD_FLOOR)
        self.output_mean_, self.output_std_ = _zscore_stats(deltas, OUTPUT_STD_FLOOR)
        x = (features - self.input_mean_) / self.input_std_
        y = (deltas - self.output_mean_) / self.output_std_
        self.weights_, self.biases_, self.loss_history_ = self._train(x, y)
        lengths = [max(1, len(p) - 1) for p in paths]
        self.expected_steps_ = int(round(np.mean(lengths)))
        self.horizon_steps_ = int(np.ceil(self.horizon_factor * max(lengths)))
        self.progress_profile_ = mean_progress_profile(states)

    def _paths(self, states: list[np.ndarray]) -> list[np.ndarray]:
        """What the policy learns to step along: the demonstrations at equal path steps (``path_step`` > 0),
        else at the training dt (the study's)."""
        step = float(self.path_step)
        return [arc_length_path(s, step) for s in states] if step > 0 else states

    def _training_data(self, paths: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
        """[state, goal] inputs (M, 12) and one-step deltas (M, 6): the demonstrated pairs, the relabelled
        goals' and the corrective copies of both."""
        rng = np.random.default_rng([int(self.seed), 7])
        demonstrated = training_pairs(paths)
        relabelled = hindsight_pairs(paths, int(self.hindsight_goals), float(self.hindsight_min_fraction), rng)
        inputs, deltas = np.vstack([demonstrated[0], relabelled[0]]), np.vstack([demonstrated[1], relabelled[1]])
        return corrective_pairs(inputs, deltas, self.corrective_noise, int(self.corrective_copies),
                                float(self.corrective_gain), float(self.rotation_noise_per_m), rng)

    def _features(self, state_goal: np.ndarray) -> np.ndarray:
        """Network inputs of (..., 12) [state, goal] rows: the state relative to the goal (..., 6) when
        ``goal_relative``, else both as they are (the study's input)."""
        if self.goal_relative:
            return state_goal[..., :6] - state_goal[..., 6:]
        return state_goal

    def _train(self, x: np.ndarray, y: np.ndarray):
        """Adam on the MSE; returns per-layer weights and biases (float32 numpy) and the per-epoch loss."""
        torch = _import_torch()
        from tqdm import tqdm

        previous_threads = torch.get_num_threads()
        previous_deterministic = torch.are_deterministic_algorithms_enabled()
        torch.set_num_threads(1)  # tiny network: one thread is fastest and makes reductions reproducible
        torch.use_deterministic_algorithms(True)
        try:
            with torch.random.fork_rng(devices=[]):
                torch.manual_seed(int(self.seed))
                network = self._build_network(torch, x.shape[1], y.shape[1])
            generator = torch.Generator().manual_seed(int(self.seed))
            inputs = torch.as_tensor(x, dtype=torch.float32)
            targets = torch.as_tensor(y, dtype=torch.float32)
            optimiser = torch.optim.Adam(network.parameters(), lr=float(self.learning_rate),
                                         weight_decay=float(self.weight_decay))
            losses = np.empty(int(self.epochs))
            progress = tqdm(range(int(self.epochs)), desc="gcbc training", unit="epoch", file=sys.stderr,
                            disable=None if self.verbose else True, leave=False)
            for epoch in progress:
                losses[epoch] = _train_epoch(torch, network, optimiser, inputs, targets, int(self.batch_size),
                                             generator)
                if epoch % 50 == 0:
                    progress.set_postfix(loss=f"{losses[epoch]:.3g}")
            progress.close()
            linears = [m for m in network if isinstance(m, torch.nn.Linear)]
            weights = [m.weight.detach().numpy().copy() for m in linears]
            biases = [m.bias.detach().numpy().copy() for m in linears]
        finally:
            torch.set_num_threads(previous_threads)
            torch.use_deterministic_algorithms(previous_deterministic)
        return weights, biases, losses

    def _build_network(self, torch, n_in: int, n_out: int):
        layers, width = [], n_in
        activation = torch.nn.ReLU if self.activation == "relu" else torch.nn.Tanh
        for size in self.hidden:
            layers += [torch.nn.Linear(width, int(size)), activation()]
            width = int(size)
        layers.append(torch.nn.Linear(width, n_out))
        return torch.nn.Sequential(*layers)

    # --- generation ---------------------------------------------------------------------------------------
    def network_delta(self, state: np.ndarray, goal: np.ndarray) -> np.ndarray:
        """The network's one-step delta (6,) for a 6-D ``state`` and ``goal``."""
        self._check_fitted()
        x = (self._features(np.concatenate([state, goal])) - self.input_mean_) / self.input_std_
        for k, (weight, bias) in enumerate(zip(self.weights_, self.biases_, strict=True)):
            x = weight.astype(float) @ x + bias
            if k < len(self.weights_) - 1:
                x = np.maximum(x, 0.0) if self.activation == "relu" else np.tanh(x)
        return x * self.output_std_ + self.output_mean_

    def predict_delta(self, state: np.ndarray, goal: np.ndarray) -> np.ndarray:
        """The policy's one-step state delta (6,): the network's, blended into the attractor's
        -``attractor_rate`` (state - goal) within ``attractor_radius`` of the goal (module docstring)."""
        offset = np.asarray(state, dtype=float) - goal
        radius = float(self.attractor_radius)
        weight = 1.0 if radius <= 0 else min(1.0, float(pose_distance(offset)) / radius) ** 2
        learned = self.network_delta(state, goal)
        return learned if weight >= 1.0 else weight * learned - (1.0 - weight) * float(self.attractor_rate) * offset

    def rollout(self, start: np.ndarray, goal: np.ndarray) -> tuple[np.ndarray, bool]:
        """States (K, 6) of the policy rolled out from ``start`` at the training dt with ``goal`` fixed, and
        whether the goal tolerance was reached before the horizon."""
        tolerances = np.array([self.position_tolerance, np.radians(self.orientation_tolerance_deg)])
        earliest_stop = int(np.ceil(self.min_phase * self.expected_steps_))
        states = [np.asarray(start, dtype=float)]
        misses = [_tolerance_ratio(states[0], goal, tolerances)]
        for step in range(1, int(self.horizon_steps_) + 1):
            state = states[-1] + self.predict_delta(states[-1], goal)
            if not np.all(np.isfinite(state)):
                break
            states.append(state)
            misses.append(_tolerance_ratio(state, goal, tolerances))
            if step >= earliest_stop and misses[-1] <= 1.0:
                return np.array(states), True
        if self.trim_to_closest and len(states) > earliest_stop + 1:
            closest = earliest_stop + int(np.argmin(misses[earliest_stop:]))
            states = states[:closest + 1]
        return np.array(states), False

    def _generate(self, start: np.ndarray, goal: np.ndarray, duration: float | None, dt: float) -> Rollout:
        states, _ = self.rollout(start, goal)
        if float(self.path_step) > 0:
            t = sample_times(self.mean_duration_ if duration is None else duration, dt)
            return Rollout(t, retime(states, self.progress_profile_, t), t / t[-1])  # gripper by phase
        return self._uniformly_timed(states, duration, dt)

    def _uniformly_timed(self, states: np.ndarray, duration: float | None, dt: float) -> Rollout:
        """The rollout's steps spread evenly over ``duration`` (default: its own length at the training dt);
        the gripper phase is step / expected steps, reaching 1 at the end of a rollout that converged early
        and held at 1 while a slow rollout keeps going (the study's rollout)."""
        steps = np.arange(len(states), dtype=float)
        phase = np.minimum(1.0, steps / max(1.0, min(len(states) - 1, self.expected_steps_)))
        natural = steps * self.dt
        if duration is None:
            duration = float(natural[-1]) if len(states) > 1 else self.dt
        scaled = natural * (duration / natural[-1]) if natural[-1] > 0 else natural
        t = sample_times(duration, dt)
        if len(states) == 1:
            return Rollout(t, np.repeat(states, len(t), axis=0), np.ones_like(t))
        state = np.column_stack([np.interp(t, scaled, states[:, k]) for k in range(states.shape[1])])
        return Rollout(t, state, np.interp(t, scaled, phase))

    # --- persistence --------------------------------------------------------------------------------------
    def _learned_state(self) -> dict[str, np.ndarray]:
        arrays = super()._learned_state()
        for k, (weight, bias) in enumerate(zip(self.weights_, self.biases_, strict=True)):
            arrays[f"layer{k}_weight"] = weight
            arrays[f"layer{k}_bias"] = bias
        return arrays

    def _restore_learned_state(self, arrays: dict[str, np.ndarray]) -> None:
        super()._restore_learned_state(arrays)
        n_layers = len(self.hidden) + 1
        self.weights_ = [arrays[f"layer{k}_weight"] for k in range(n_layers)]
        self.biases_ = [arrays[f"layer{k}_bias"] for k in range(n_layers)]
        widths = [len(self.input_mean_), *map(int, self.hidden), len(self.output_mean_)]
        for k, (weight, bias) in enumerate(zip(self.weights_, self.biases_, strict=True)):
            if weight.shape != (widths[k + 1], widths[k]) or bias.shape != (widths[k + 1],):
                raise ValueError(f"gcbc layer {k} has shape {weight.shape}, expected {(widths[k + 1], widths[k])}")


def _zscore_stats(data: np.ndarray, floor: float) -> tuple[np.ndarray, np.ndarray]:
    """Per-column mean and standard deviation (at least ``floor``) for the z-score of eq. 5."""
    return data.mean(axis=0), np.maximum(data.std(axis=0), floor)


def _tolerance_ratio(state: np.ndarray, goal: np.ndarray, tolerances: np.ndarray) -> float:
    """Distance to the goal in units of the tolerances: max(position error / position tolerance [m],
    rotation-vector error / orientation tolerance [rad]); the goal is reached when this is <= 1."""
    errors = np.array([np.linalg.norm(state[:3] - goal[:3]), np.linalg.norm(state[3:] - goal[3:])])
    return float(np.max(errors / tolerances))


def _import_torch():
    """torch, an optional dependency (``skilldsl[gcbc]``): only training needs it, not loading or rollouts."""
    try:
        import torch
    except ModuleNotFoundError as error:
        if error.name != "torch":
            raise
        raise UserError("training a gcbc model needs torch, which is not installed: "
                        "pip install 'skilldsl[gcbc]' (or choose another encoder: dmp, rdmp, gmr, tpgmm)") from None
    return torch


def _train_epoch(torch, network, optimiser, inputs, targets, batch_size: int, generator) -> float:
    """One pass over shuffled mini-batches; returns the sample-weighted mean MSE [z-scored units^2]."""
    order = torch.randperm(inputs.shape[0], generator=generator)
    total = 0.0
    for begin in range(0, inputs.shape[0], batch_size):
        index = order[begin:begin + batch_size]
        optimiser.zero_grad()
        loss = torch.nn.functional.mse_loss(network(inputs[index]), targets[index])
        loss.backward()
        optimiser.step()
        total += float(loss.detach()) * len(index)
    return total / inputs.shape[0]
