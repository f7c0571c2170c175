"""Speed of our ``dmp`` encoder against movement_primitives' DMP on the same data (not part of the tests).

Data: 9 demonstrations of 700 samples (dt = 0.02 s, 13.98 s), 6-D (position + rotation vector), all with
the same hyperparameters (alpha_z = 25, beta_z = 6.25, 100 basis functions per dimension); then the same
with nine different durations (640..760 samples), where demonstrations cannot share the basis activations
of one time grid. Both fit one DMP per demonstration and average the weights, starts and goals; both roll
out one trajectory at dt = 0.02 s.

Timed (median CPU times of ``--repeats`` rounds, all variants round-robin in each round, BLAS pinned to one
thread with threadpoolctl):

* ours, core:   the 6-D arrays in, weights out / start+goal in, 6-D states out (what movement_primitives does);
* ours, public: ``fit(trajectories)`` including the shared preprocessing (resampling, SLERP, mean
  quaternion, log map) and ``generate(start, goal)`` including the exp map to quaternions and the gripper;
* movement_primitives: ``DMP.imitate`` per demonstration + averaging / ``DMP.open_loop`` with its default
  integrator (RK4 in Cython, internal step 1 ms) and with its Euler integrator at the output step.

Our rollout runs on past tau until converged; movement_primitives' stops at tau. Install:
``pip install -e .[bench]``; run: ``python benchmarks/bench_dmp.py``.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import numpy as np
from scipy.spatial.transform import Rotation
from threadpoolctl import threadpool_limits

from skilldsl.demos import Trajectory, preprocess, to_state
from skilldsl.encoders import make_encoder
from skilldsl.geometry import Pose

N_DEMOS, N_SAMPLES, DT, N_BASIS = 9, 700, 0.02, 100


def demonstrations(lengths: list[int], seed: int = 0) -> list[Trajectory]:
    """Minimum-jerk reaching motions of ``lengths`` samples each, with a random lift and a random turn."""
    rng = np.random.default_rng(seed)
    reference = Rotation.from_euler("x", 180, degrees=True)
    demos = []
    for n in lengths:
        t = np.arange(n) * DT
        u = t / t[-1]
        s = 10 * u**3 - 15 * u**4 + 6 * u**5
        start = np.array([0.3, -0.1, 0.2]) + rng.normal(scale=0.02, size=3)
        goal = np.array([0.5, 0.15, 0.1]) + rng.normal(scale=0.02, size=3)
        position = start + np.outer(s, goal - start)
        position[:, 2] += rng.uniform(0.03, 0.08) * 64 * u**3 * (1 - u) ** 3
        turn = Rotation.from_rotvec(np.outer(s, rng.normal(scale=0.3, size=3)))
        demos.append(Trajectory(t, position, (reference * turn).as_quat(), np.ones(n)))
    return demos


def median_times(fns: dict[str, Callable[[], object]], repeats: int) -> dict[str, float]:
    """Median CPU time [s] of each function over ``repeats`` rounds, after one warm-up call each.

    CPU time of the process (BLAS is pinned to one thread) rather than wall time, so that other work on a
    shared machine does not count; the functions run round-robin so that what remains of load effects
    (caches, frequency) hits all of them alike."""
    times: dict[str, list[float]] = {name: [] for name in fns}
    for fn in fns.values():
        fn()
    for _ in range(repeats):
        for name, fn in fns.items():
            t0 = time.process_time()
            fn()
            times[name].append(time.process_time() - t0)
    return {name: float(np.median(values)) for name, values in times.items()}


def theirs(states: list[np.ndarray], grids: list[np.ndarray]):
    """movement_primitives on the same 6-D states: (fit, rollout with its default integrator, rollout with
    its Euler integrator stepping at the output step)."""
    from movement_primitives.dmp import DMP as MPDMP

    duration = float(np.mean([t[-1] for t in grids]))

    def fit():
        dmp = MPDMP(n_dims=6, execution_time=duration, dt=DT, n_weights_per_dim=N_BASIS)
        weights, starts, goals = [], [], []
        for t, y in zip(grids, states, strict=True):
            dmp.imitate(t, y)
            weights.append(dmp.forcing_term.weights_.copy())
            starts.append(dmp.start_y.copy())
            goals.append(dmp.goal_y.copy())
        dmp.forcing_term.weights_[:, :] = np.mean(weights, axis=0)
        dmp.configure(start_y=np.mean(starts, axis=0), goal_y=np.mean(goals, axis=0))
        return dmp

    dmp = fit()
    euler = fit()
    euler.int_dt = DT
    return fit, dmp.open_loop, lambda: euler.open_loop(step_function="euler-cython")


def compare(title: str, demos: list[Trajectory], repeats: int) -> None:
    """Time both libraries on ``demos`` and print one table."""
    ours = make_encoder("dmp", n_basis=N_BASIS, dt=DT).fit(demos)
    processed = [preprocess(d, DT) for d in demos]
    states = [to_state(d, ours.reference_quaternion_) for d in processed]
    # both roll out from the mean demonstrated start to the mean goal (what movement_primitives configures)
    start_vec, goal_vec = ours.start_, ours.goal_
    start = Pose.from_vector(start_vec, ours.reference_quaternion_)
    goal = Pose.from_vector(goal_vec, ours.reference_quaternion_)

    mp_fit, mp_rollout, mp_rollout_euler = theirs(states, [d.t for d in processed])
    with threadpool_limits(limits=1):
        m = median_times({
            "core_fit": lambda: ours._fit(states, processed),
            "public_fit": lambda: make_encoder("dmp", n_basis=N_BASIS, dt=DT).fit(demos),
            "preprocess": lambda: [to_state(preprocess(d, DT), ours.reference_quaternion_) for d in demos],
            "their_fit": mp_fit,
            "core_rollout": lambda: ours._generate(start_vec, goal_vec, None, DT),
            "public_rollout": lambda: ours.generate(start, goal, dt=DT),
            "their_rollout": mp_rollout,
            "their_rollout_euler": mp_rollout_euler,
        }, repeats)

    rollout = ours._generate(start_vec, goal_vec, None, DT)
    _, their_states = mp_rollout()
    print(f"\n{title}")
    print(f"rollout lengths: ours {len(rollout.state)} samples (to convergence), movement_primitives "
          f"{len(their_states)} (to tau)")
    if len({len(x) for x in states}) == 1:
        mean_demo = np.mean(states, axis=0)
        print(f"max |rollout - mean demonstration| over tau [mm or mrad]: ours "
              f"{np.abs(rollout.state[:len(mean_demo)] - mean_demo).max() * 1000:.3f}, movement_primitives "
              f"{np.abs(their_states - mean_demo).max() * 1000:.3f}")
    rows = [("fit", m["core_fit"], m["public_fit"], m["their_fit"], None),
            ("rollout", m["core_rollout"], m["public_rollout"], m["their_rollout"], m["their_rollout_euler"])]
    print(f"{'':8} {'ours core':>10} {'ours public':>12} {'mp':>10} {'mp/ours core':>13} {'mp/ours public':>15}")
    for name, core, public, mp, mp_euler in rows:
        print(f"{name:8} {core * 1e3:8.2f}ms {public * 1e3:10.2f}ms {mp * 1e3:8.2f}ms {mp / core:12.1f}x "
              f"{mp / public:14.1f}x")
        if mp_euler is not None:
            print(f"{'':8} {'':10} {'':12} {mp_euler * 1e3:8.2f}ms {mp_euler / core:12.1f}x "
                  f"{mp_euler / public:14.1f}x   (mp Euler-Cython at dt)")
    print(f"(of ours public fit: {m['preprocess'] * 1e3:.2f} ms are the shared preprocessing and log map, "
          f"skilldsl.demos.preprocess + to_state)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=15)
    args = parser.parse_args()
    print(f"{N_DEMOS} demonstrations, 6-D, {N_BASIS} basis functions, dt {DT} s; medians of {args.repeats} "
          f"runs (CPU time), 1 BLAS thread; mp = movement_primitives")
    compare(f"A. {N_DEMOS} x {N_SAMPLES} samples (one shared time grid)", demonstrations([N_SAMPLES] * N_DEMOS),
            args.repeats)
    lengths = list(np.linspace(N_SAMPLES - 60, N_SAMPLES + 60, N_DEMOS).astype(int))
    compare(f"B. {lengths[0]}..{lengths[-1]} samples (nine different durations)", demonstrations(lengths),
            args.repeats)


if __name__ == "__main__":
    main()
