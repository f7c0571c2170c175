"""The figures of docs/assembly.md's "The bounded search" and docs/bls.md's "Predictions outside the training
range", measured in the peg-in-ring cell (dev seeds: nothing here draws from the test split).

- contacts: one insertion from 0.5-12 mm off the true ring centre at 8 directions (``--directions``): how far
  the peg descends before the contact, and what the task's initial BLS (tasks/peg_ring_init.csv) corrects by
  there: the corrections that leave the peg no closer, and the longest one;
- flipped: one trial of tasks/peg_ring.task from an estimate 5 mm off the ring at 4 directions, with the task's
  BLS fitted on its initial data with the labels' sign flipped: the fallback's attempts.

    python docs/eval/peg_search.py            (from the repository's root; about 3 min of CPU)
"""

from __future__ import annotations

import argparse

import numpy as np
from threadpoolctl import threadpool_limits

import skilldsl
from skilldsl.assembly.dataset import insertion_sample
from skilldsl.assembly.geometry import RING_XY
from skilldsl.assembly.trial import run_tree_trial
from skilldsl.compiler.tree import compile_task
from skilldsl.learning.bls import BroadLearningSystem
from skilldsl.nodes.bls import BLSPredict, PolicyStore, load_policy_data
from skilldsl.shipped import TASKS

RADII_MM = (0.5, 1.0, 1.5, 2, 3, 4, 5, 6, 7, 8, 9, 10, 12)


def ring_policy(compiled):
    """The task's BLS policy spec and its initial data set (X, Y)."""
    spec = next(node.spec for node in compiled.root.iterate() if isinstance(node, BLSPredict))
    return spec, load_policy_data(spec.data, list(spec.outputs))


def contacts(task, directions: int) -> None:
    compiled = compile_task(task)
    spec, (X0, Y0) = ring_policy(compiled)
    model = BroadLearningSystem(**dict(spec.hyperparameters)).fit(X0, Y0)
    print(f"initial data: {len(X0)} samples, offsets up to {1e3 * np.abs(Y0).max():.1f} mm per axis")
    print("| off centre [mm] | contacts | descent before contact [mm] | raw corrections no closer | longest [mm] |")
    print("|---|---|---|---|---|")
    for radius in RADII_MM:
        rows = []
        for k in range(directions):
            angle = 2 * np.pi * k / directions + 0.3
            start = np.asarray(RING_XY) + radius * 1e-3 * np.array([np.cos(angle), np.sin(angle)])
            x, y, contact = insertion_sample(task, compiled.params, start, 900 + k)
            if contact:
                rows.append((x, y))
        if not rows:
            print(f"| {radius} | 0 | - | - | - |")
            continue
        X, Y = (np.array(column) for column in zip(*rows, strict=True))
        P = model.predict(X, out_of_range="allow")
        no_closer = int(np.sum(np.linalg.norm(P - Y, axis=1) >= np.linalg.norm(Y, axis=1)))
        descent = 10 * X[:, -1]      # the policy's last input: (approach_z - tcp().z) / 1 cm
        print(f"| {radius} | {len(rows)} | {descent.min():.1f}-{descent.max():.1f} | {no_closer}/{len(rows)} | "
              f"{1e3 * np.linalg.norm(P, axis=1).max():.1f} |")


def flipped(task, directions: int) -> None:
    print("| direction [rad] | status | inserted | attempts | chosen by the fallback | farthest estimate [mm] |")
    print("|---|---|---|---|---|---|")
    for k in range(directions):
        angle = 0.5 + 1.5 * k
        estimate = np.asarray(RING_XY) + 0.005 * np.array([np.cos(angle), np.sin(angle)])
        compiled = compile_task(task, params={"estimate": np.array([*estimate, 0.0])})
        spec, (X, Y) = ring_policy(compiled)
        store = PolicyStore()
        store.models[spec.name] = BroadLearningSystem(**dict(spec.hyperparameters)).fit(X, -Y)
        trial = run_tree_trial(compiled, estimate, 3, store)
        farthest = 1e3 * np.linalg.norm(trial.estimates, axis=1).max()
        print(f"| {angle:.1f} | {trial.status} | {trial.inserted} | {len(trial.points) - 1} | "
              f"{sum(trial.fallback)} | {farthest:.2f} |")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--directions", type=int, default=8, help="directions per contact radius (default 8)")
    parser.add_argument("--only", choices=("contacts", "flipped"), help="one of the two measurements")
    args = parser.parse_args()
    task = skilldsl.load_task(TASKS / "peg_ring.task")
    with threadpool_limits(1):
        if args.only in (None, "contacts"):
            contacts(task, args.directions)
        if args.only in (None, "flipped"):
            flipped(task, 4)


if __name__ == "__main__":
    main()
