"""Gaussian mixture regression speed: skilldsl's vectorised GMR against the ``gmr`` package.

Both compute the conditional mean and covariance of the 6-D pose at 700 phases from the same fitted
parameters (our ``gmr`` encoder fitted on 9 analytic demonstrations of 700 samples each): skilldsl in one
vectorised call (:meth:`GMREncoder.regress`), the ``gmr`` package with ``GMM.condition`` + ``to_mvn`` per
phase (its API for a conditional covariance). BLAS is pinned to one thread; each figure is the median of
several runs. Run::

    pip install -e '.[bench]'
    python benchmarks/bench_gmr.py [--runs 7] [--components 3]
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np
from gmr import GMM
from scipy.spatial.transform import Rotation
from threadpoolctl import threadpool_limits

from skilldsl.demos import Trajectory
from skilldsl.encoders import make_encoder

N_DEMOS, N_SAMPLES, N_PHASES, DT = 9, 700, 700, 0.02


def make_demos(seed: int = 0) -> list[Trajectory]:
    """9 minimum-jerk reaches with a lift and a turn, 700 samples each (6-D pose once encoded)."""
    rng = np.random.default_rng(seed)
    t = np.arange(N_SAMPLES) * DT
    s = t / t[-1]
    ramp = s**3 * (10 - 15 * s + 6 * s**2)
    demos = []
    for _ in range(N_DEMOS):
        start = np.array([0.3, -0.1, 0.2]) + rng.uniform(-0.03, 0.03, 3)
        goal = np.array([0.45, 0.1, 0.05]) + rng.uniform(-0.03, 0.03, 3)
        position = start + np.outer(ramp, goal - start)
        position[:, 2] += rng.uniform(0.04, 0.07) * 64 * s**3 * (1 - s) ** 3
        turn = Rotation.from_euler("zx", np.column_stack([rng.uniform(0.3, 0.6) * ramp, 0.2 * np.sin(np.pi * s)]))
        quaternion = (turn * Rotation.from_euler("x", np.pi)).as_quat()
        demos.append(Trajectory(t, position, quaternion, np.ones(N_SAMPLES)))
    return demos


def median_seconds(fn, runs: int, inner: int) -> float:
    """Median over ``runs`` of the mean wall time [s] of ``inner`` calls of ``fn``."""
    fn()   # warm-up
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        for _ in range(inner):
            fn()
        times.append((time.perf_counter() - start) / inner)
    return statistics.median(times)


def gmr_package_loop(model: GMM, phases: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The ``gmr`` package: condition on each phase, then moment-match to one Gaussian."""
    means, covs = np.empty((len(phases), 6)), np.empty((len(phases), 6, 6))
    for i, phase in enumerate(phases):
        mvn = model.condition([0], [phase]).to_mvn()
        means[i], covs[i] = mvn.mean, mvn.covariance
    return means, covs


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=7, help="timed runs (median reported)")
    parser.add_argument("--components", type=int, default=3, help="mixture components K")
    args = parser.parse_args()

    enc = make_encoder("gmr", n_components=args.components, dt=DT).fit(make_demos())
    model = GMM(n_components=enc.n_components_, priors=enc.weights_, means=enc.means_,
                covariances=enc.covariances_)
    phases = np.linspace(0.0, 1.0, N_PHASES)

    with threadpool_limits(limits=1):
        ours_mean, ours_cov = enc.regress(phases)
        ref_mean, ref_cov = gmr_package_loop(model, phases)
        mean_err = float(np.abs(ours_mean - ref_mean).max())
        cov_err = float(np.abs(ours_cov - ref_cov).max() / np.abs(ref_cov).max())
        t_ours = median_seconds(lambda: enc.regress(phases), args.runs, inner=50)
        t_ref = median_seconds(lambda: gmr_package_loop(model, phases), args.runs, inner=1)
        t_ref_mean_only = median_seconds(lambda: model.predict([0], phases[:, None]), args.runs, inner=20)

    print(f"GMR conditional mean + covariance, {N_DEMOS} demos x {N_SAMPLES} samples, 6-D pose, "
          f"K = {enc.n_components_}, {N_PHASES} phases, 1 BLAS thread, median of {args.runs} runs")
    print(f"  agreement: max |mean diff| = {mean_err:.2e} m/rad, max relative covariance diff = {cov_err:.2e}")
    print(f"  skilldsl  regress (vectorised)        {t_ours * 1e3:9.3f} ms")
    print(f"  gmr       condition + to_mvn per phase {t_ref * 1e3:9.3f} ms")
    print(f"  speed-up  {t_ref / t_ours:9.1f}x   (goal >= 20x)")
    print(f"  (for reference: gmr GMM.predict, vectorised mean only, {t_ref_mean_only * 1e3:.3f} ms; "
          f"skilldsl is {t_ref_mean_only / t_ours:.1f}x that while also giving covariances)")


if __name__ == "__main__":
    main()
