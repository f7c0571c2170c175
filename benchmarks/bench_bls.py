"""Broad Learning System: cost of an incremental update against a refit, and stability against a naive update.

Run: ``python benchmarks/bench_bls.py [--samples 1000] [--repeats 7] [--threads 1]``

1. Speed: median time of ``fit`` on N samples from scratch and of ``partial_fit`` with one new sample on a
   model fitted to N samples (each update on a fresh copy), BLAS threads pinned with threadpoolctl; prints the
   ratio (goal: >= 10 at N = 1,000).
2. Exactness and stability: 500 one-sample updates from a 5-sample start (fewer samples than nodes), for
   skilldsl's QR update and for the naive Greville update of eqs. 17-20 applied to the ridge pseudo-inverse
   A^+ = (A^T A + lambda I)^-1 A^T (with the reference code's element-wise ``C == 0`` test, and with a norm
   tolerance); prints the largest (scaled) prediction for a sample before it is learnt and the distance of the
   final weights from the batch fit.
"""

from __future__ import annotations

import argparse
import copy
import statistics
import time

import numpy as np
from threadpoolctl import threadpool_limits

from skilldsl.learning import BroadLearningSystem


def make_data(n: int, d: int = 6, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """A 6-D input (a wrench, say) and a smooth 2-D target (an offset)."""
    rng = np.random.default_rng(seed)
    X = rng.uniform(-1.0, 1.0, size=(n, d))
    return X, np.column_stack([np.sin(3.0 * X).sum(axis=1), np.cos(2.0 * X).sum(axis=1)])


def median_seconds(function, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def bench_speed(n: int, repeats: int) -> None:
    X, Y = make_data(n + repeats * 10)
    fit_s = median_seconds(lambda: BroadLearningSystem().fit(X[:n], Y[:n]), repeats)
    base = BroadLearningSystem().fit(X[:n], Y[:n])
    copies = [copy.deepcopy(base) for _ in range(repeats * 10)]
    samples = iter(range(n, n + repeats * 10))

    def one_update():
        i = next(samples)
        copies[i - n].partial_fit(X[i:i + 1], Y[i:i + 1])

    update_s = median_seconds(one_update, repeats * 10)
    grow_s = median_seconds(lambda: copy.deepcopy(base).add_enhancement_nodes(10), repeats)
    print(f"N = {n} samples, {base.n_nodes_} nodes, d = {X.shape[1]}, p = {Y.shape[1]}")
    print(f"  fit from scratch           {fit_s * 1e3:8.3f} ms  (median of {repeats})")
    print(f"  partial_fit, 1 sample      {update_s * 1e3:8.3f} ms  (median of {repeats * 10})")
    print(f"  ratio fit / partial_fit    {fit_s / update_s:8.1f} x  (goal >= 10)")
    print(f"  add_enhancement_nodes(10)  {grow_s * 1e3:8.3f} ms  (refactors from the stored data, incl. a copy)")


def naive_greville(A0: np.ndarray, Y0: np.ndarray, rows, ridge: float, tolerance: float | None):
    """Eqs. 17-20 on the ridge pseudo-inverse; ``tolerance`` None = the reference code's element-wise test."""
    L = A0.shape[1]
    A, A_plus = A0, np.linalg.solve(A0.T @ A0 + ridge * np.eye(L), A0.T)
    W = A_plus @ Y0
    largest = 0.0
    for a, y in rows:
        largest = max(largest, float(np.abs(a @ W).max()))       # prediction for the sample before learning it
        D = a @ A_plus
        C = a - D @ A
        nonzero = not (C == 0).any() if tolerance is None else np.linalg.norm(C) > tolerance * np.linalg.norm(a)
        B = np.linalg.pinv(C) if nonzero else A_plus @ D.T @ np.linalg.inv(np.eye(len(a)) + D @ D.T)
        W = W + B @ (y - a @ W)
        A_plus = np.hstack([A_plus - B @ D, B])
        A = np.vstack([A, a])
    return W, largest


def bench_stability(ridge: float) -> None:
    X, Y = make_data(505, seed=1)
    model = BroadLearningSystem(ridge=ridge).fit(X[:5], Y[:5])
    A = model.transform(X)
    Ys = (Y - model.output_offset_) / model.output_scale_
    L = A.shape[1]
    batch = np.linalg.lstsq(np.vstack([A, np.sqrt(ridge) * np.eye(L)]), np.vstack([Ys, np.zeros((L, 2))]),
                            rcond=None)[0]
    largest = 0.0
    for i in range(5, 505):
        largest = max(largest, float(np.abs(model.transform(X[i:i + 1]) @ model.coef_).max()))
        model.partial_fit(X[i:i + 1], Y[i:i + 1])
    rows = [(A[i:i + 1], Ys[i:i + 1]) for i in range(5, 505)]
    print(f"500 one-sample updates from 5 samples ({L} nodes), ridge = {ridge:g}, scaled targets |Y| <= "
          f"{np.abs(Ys).max():.1f}:")
    print(f"  {'method':34s} {'max |prediction|':>17s} {'|W - W_batch| / |W_batch|':>27s}")
    relative = np.linalg.norm(model.coef_ - batch) / np.linalg.norm(batch)
    print(f"  {'skilldsl (QR, square-root RLS)':34s} {largest:17.3g} {relative:27.2e}")
    for label, tolerance in (("naive Greville, C == 0 element-wise", None), ("naive Greville, |C| tolerance", 1e-8)):
        with np.errstate(all="ignore"):
            W, peak = naive_greville(A[:5], Ys[:5], rows, ridge, tolerance)
        relative = np.linalg.norm(W - batch) / np.linalg.norm(batch)
        print(f"  {label:34s} {peak:17.3g} {relative:27.2e}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=1000)
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--threads", type=int, default=1, help="BLAS threads (pinned with threadpoolctl)")
    args = parser.parse_args()
    with threadpool_limits(limits=args.threads):
        print(f"BLAS threads pinned to {args.threads}")
        bench_speed(args.samples, args.repeats)
        for ridge in (BroadLearningSystem().ridge, 1e-8):
            print()
            bench_stability(ridge)


if __name__ == "__main__":
    main()
