"""The peg-in-ring experiment (the paper's experiment B): many insertions, one BLS learning across them.

:func:`run_peg_ring_trials` runs the task's tree (``tasks/peg_ring.task``) once per trial in a fresh cell: the
ring at :data:`~skilldsl.assembly.geometry.RING_XY`, the peg starting above a prior estimate drawn uniformly 1-5
mm from the true centre (uniform radius, uniform direction). One :class:`~skilldsl.nodes.bls.PolicyStore` is
shared by all trials, so the BLS initialised from the task's data set keeps learning from each success.

Counting follows the paper's Figure 11 (start s, attempts a, b, success at f: "after two attempts at a and b,
it is finally inserted successfully at f", three attempts): the insertion at the start point is not an
attempt; every insertion made after a BLS prediction is one. ``attempts`` is therefore the number of
predictions of the trial (0 when the peg went in at the start point); ``insertions`` = attempts + 1.

:func:`run_blind_baseline` is the same cell without a BLS: after a failed insertion at the estimate the peg
tries the points of an Archimedean spiral around it (:func:`spiral_points`), the classical blind search.
"""

from __future__ import annotations

import sys
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from skilldsl.assembly.geometry import RING_XY, PegRingGeometry
from skilldsl.assembly.motions import MotionFailed, insert, move, move_to_height
from skilldsl.shipped import TASKS

DEFAULT_TASK = TASKS / "peg_ring.task"
BLOCK = 10


@dataclass
class TrialResult:
    """One insertion task: the start offset from the true centre [m], attempts (see the module docstring),
    every insertion point (TCP xy relative to the true ring centre [m], in order; the last is the success
    point when ``success``), ground-truth success, and robot / wall time [s]."""

    trial: int
    start_offset: list[float]
    attempts: int
    success: bool
    points: list[list[float]] = field(default_factory=list)
    sim_time: float = 0.0
    wall_time: float = 0.0
    status: str = ""

    @property
    def insertions(self) -> int:
        return self.attempts + 1


def start_offsets(trials: int, seed: int, low: float = 0.001, high: float = 0.005) -> np.ndarray:
    """(trials, 2) offsets [m] of the prior estimate from the true centre: radius uniform in [low, high], direction
    uniform. All radii are drawn before the directions, so trial i's offset depends on ``trials`` too."""
    rng = np.random.default_rng([seed, 5])
    radius = rng.uniform(low, high, trials)
    angle = rng.uniform(0.0, 2 * np.pi, trials)
    return radius[:, None] * np.column_stack([np.cos(angle), np.sin(angle)])


def _progress(iterable, total: int, desc: str, enabled: bool | None):
    if enabled is None:
        enabled = sys.stderr.isatty()
    if not enabled:
        return iterable
    from tqdm import tqdm

    return tqdm(iterable, total=total, desc=desc, file=sys.stderr)


def run_peg_ring_trials(trials: int = 100, seed: int = 0, task_path: str | Path = DEFAULT_TASK,
                        store=None, progress: bool | None = None, max_time: float = 400.0,
                        learning: bool = True, record: str | Path | None = None, arm=None) -> list[TrialResult]:
    """Run ``trials`` insertions with the task's tree, one BLS learning across them (see the module docstring).

    ``store`` (a :class:`~skilldsl.nodes.bls.PolicyStore`) is created from the task when None; pass one to
    continue learning. ``learning=False`` keeps the initial BLS frozen (the ablation). ``record``: a folder
    to record every trial into (:func:`trial_folder`; :class:`~skilldsl.replay.RunRecorder`, which does not
    change the runs). ``arm``: the cell's arm (default the xArm6). Deterministic for a given seed.
    """
    import skilldsl
    from skilldsl.api import with_robot_defaults
    from skilldsl.assembly.trial import run_tree_trial
    from skilldsl.compiler.tree import compile_task
    from skilldsl.replay import RunRecorder

    task = task_path if hasattr(task_path, "policies") else skilldsl.load_task(task_path)
    task = with_robot_defaults(task, arm, keep={"estimate"})
    if store is None:
        store = _store(learning)
    results = []
    for i, offset in _progress(enumerate(start_offsets(trials, seed)), trials, "peg-ring (BLS)", progress):
        estimate = np.asarray(RING_XY) + offset
        compiled = compile_task(task, params={"estimate": np.array([estimate[0], estimate[1], 0.0])})
        recorder = None if record is None else RunRecorder(trial_folder(record, i))
        wall = time.perf_counter()
        try:
            trial = run_tree_trial(compiled, estimate, seed * 100_003 + i, store, max_time, recorder=recorder, arm=arm)
        finally:
            if recorder is not None:
                recorder.close()
        results.append(TrialResult(i, offset.tolist(), len(trial.points) - 1, trial.inserted, trial.points,
                                   trial.sim_time, time.perf_counter() - wall, trial.status))
    return results


def trial_folder(record: str | Path, trial: int) -> Path:
    """Where :func:`run_peg_ring_trials` records trial ``trial`` in the folder ``record``."""
    return Path(record) / f"trial_{trial:03d}"


def wrench_only_task(task, data_path: str | Path, seed: int = 0):
    """The paper's exact policy: the task with the ring policy's inputs cut to the wrench (its first two input
    expressions), with an initial data set for those inputs collected now into ``data_path``."""
    import dataclasses

    from skilldsl.assembly.dataset import collect_initial_dataset
    from skilldsl.compiler.tree import compile_task
    from skilldsl.nodes.bls import save_policy_data

    policy = task.policy("ring")
    lean = dataclasses.replace(policy, inputs=policy.inputs[:2], data=str(Path(data_path).resolve()))
    variant = dataclasses.replace(task, policies=tuple(lean if p.name == "ring" else p for p in task.policies))
    variant = dataclasses.replace(variant, path=task.path)
    X, Y = collect_initial_dataset(variant, compile_task(variant).params, seed=seed)
    save_policy_data(data_path, X, Y, list(lean.outputs))
    return variant


def _store(learning: bool):
    from skilldsl.nodes.bls import PolicyStore

    class FrozenPolicyStore(PolicyStore):
        """Records the updates a learning run would make, never applies them."""

        def learn(self, spec, update) -> None:
            self.updates.append(update)

    return PolicyStore() if learning else FrozenPolicyStore()


def spiral_points(pitch: float = 0.0010, step: float = 0.0009, radius: float = 0.0065) -> np.ndarray:
    """(K, 2) points [m] along the Archimedean spiral r = pitch * phi / (2 pi), ``step`` apart along the arc,
    out to ``radius``; the first is the centre."""
    points, phi = [np.zeros(2)], 0.0
    b = pitch / (2 * np.pi)
    while True:
        r = b * phi
        phi += step / max(np.hypot(r, b), 1e-9)
        r = b * phi
        if r > radius:
            return np.array(points)
        points.append(r * np.array([np.cos(phi), np.sin(phi)]))


def _blind_trial(i: int, offset: np.ndarray, seed: int, params: dict, max_attempts: int, arm=None) -> TrialResult:
    from skilldsl.assembly.scene import peg_ring_scene
    from skilldsl.assembly.scoring import PegInRing
    from skilldsl.launch.robots import robot_kind
    from skilldsl.launch.scoring import RunInfo
    from skilldsl.sim.description import load_robot

    start = np.asarray(RING_XY) + offset
    scene = peg_ring_scene(start)
    robot = robot_kind("pybullet").build(scene, seed * 100_003 + i, load_robot(arm))
    score = PegInRing(robot, RunInfo(None, scene, None))
    geometry = PegRingGeometry()
    wall = time.perf_counter()
    points, success = [], False
    try:
        spiral = spiral_points()[: max_attempts + 1]
        for k, relative in enumerate(spiral):
            if k:
                move_to_height(robot, params["retract_z"], 0.6)
                target = geometry.tcp_above(start + relative, params["retract_z"])
                move(robot, target, 0.8)
                move_to_height(robot, params["approach_z"], 0.6)
            result = insert(robot, params["insert_depth"], params["insert_time"], params["h1"])
            points.append(score.peg_offset().tolist())
            if result.tcp.position[2] < params["inserted_z"]:
                success = score.peg_inserted()
                break
    except MotionFailed:
        success = False
    finally:
        robot.close()
    return TrialResult(i, offset.tolist(), len(points) - 1, success, points, robot.time,
                       time.perf_counter() - wall, "SUCCESS" if success else "FAILURE")


def run_blind_baseline(trials: int = 100, seed: int = 0, task_path: str | Path = DEFAULT_TASK,
                       progress: bool | None = None, max_attempts: int = 150, arm=None) -> list[TrialResult]:
    """The same start positions, no BLS: a blind spiral search from the estimate (see the module docstring)."""
    from skilldsl.api import with_robot_defaults
    from skilldsl.compiler.tree import compile_task
    from skilldsl.lang.loader import load_task

    params = compile_task(with_robot_defaults(load_task(task_path), arm)).params
    offsets = start_offsets(trials, seed)
    return [_blind_trial(i, o, seed, params, max_attempts, arm)
            for i, o in _progress(enumerate(offsets), trials, "peg-ring (spiral)", progress)]


def block_means(results: list[TrialResult], block: int = BLOCK) -> list[float]:
    """Mean attempts of each block of ``block`` consecutive trials."""
    attempts = np.array([r.attempts for r in results], dtype=float)
    return [float(attempts[k:k + block].mean()) for k in range(0, len(attempts), block)]


def summarise(results: list[TrialResult], block: int = BLOCK) -> dict:
    """Table II numbers and more: per-block means, mean after the first 20 trials, success rate, times."""
    attempts = np.array([r.attempts for r in results], dtype=float)
    return {
        "trials": len(results),
        "block_means": block_means(results, block),
        "mean_attempts": float(attempts.mean()) if len(attempts) else float("nan"),
        "mean_attempts_after_20": float(attempts[20:].mean()) if len(attempts) > 20 else float("nan"),
        "median_attempts_after_20": float(np.median(attempts[20:])) if len(attempts) > 20 else float("nan"),
        "max_attempts_after_20": int(attempts[20:].max()) if len(attempts) > 20 else None,
        "success_rate": float(np.mean([r.success for r in results])) if results else float("nan"),
        "mean_sim_time_s": float(np.mean([r.sim_time for r in results])) if results else float("nan"),
        "wall_time_s": float(sum(r.wall_time for r in results)),
    }


def results_to_dicts(results: list[TrialResult]) -> list[dict]:
    return [{**asdict(r), "insertions": r.insertions} for r in results]
