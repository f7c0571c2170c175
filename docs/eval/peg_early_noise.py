"""How much a last-bit difference moves the peg-in-ring campaign's first 20 trials, for docs/assembly.md's "Is
learning ever worse than frozen early on?".

Trials 1-20 of the test campaign's learning and frozen BLS runs (`skilldsl eval tasks/peg_ring.task --campaign
peg_ring --trials 100 --split test --seeds 0,1,2,3,4`: the same run seeds and the first 20 of its 100 start
offsets, one thread per native pool), as run and with every arm joint's initial angle 1e-9 rad higher or
lower (tests/golden/perturbations.py's "joints+1e-9" and "joints-1e-9", the stand-ins for another machine's last
bits). Prints per base seed and shift the mean attempts of each variant, learning minus frozen with a 95%
interval (Student's t over the paired trials: both variants see the same start offsets), and how many of the
20 trials took as many attempts as unshifted::

    python docs/eval/peg_early_noise.py            (from the repository's root; about 15 min on 2 cores)
"""

from __future__ import annotations

import argparse
from concurrent.futures import ProcessPoolExecutor

import numpy as np
from scipy import stats

TASK = "tasks/peg_ring.task"
CAMPAIGN_TRIALS = 100
SHIFTS = (0.0, 1e-9, -1e-9)
VARIANTS = ("bls", "bls_frozen")


def first_trials(job: tuple[str, int, float, int]) -> list[int]:
    """Attempts of the first ``first`` trials of ``variant``'s run at ``base_seed``, joints shifted by ``shift``."""
    variant, base_seed, shift, first = job
    import skilldsl.assembly.experiment as experiment
    from skilldsl.assembly.report import learning_run
    from skilldsl.evaluation.splits import set_seed
    from skilldsl.evaluation.threads import one_thread
    from skilldsl.sim.arm import Arm

    offsets = experiment.start_offsets       # a trial's offset depends on the run's trial count: the campaign's
    experiment.start_offsets = lambda trials, seed, *a, **k: offsets(CAMPAIGN_TRIALS, seed, *a, **k)[:trials]
    if shift:
        reset = Arm.reset
        Arm.reset = lambda self, q, grip_q=None: reset(self, np.asarray(q, dtype=float) + shift, grip_q)
    with one_thread():
        _, trials = learning_run(variant, TASK, first, set_seed("test", "peg_ring", base_seed))
    return [t["attempts"] for t in trials]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", default="0,1,2,3,4", help="base seeds, comma-separated")
    parser.add_argument("--first", type=int, default=20, help="trials from the start of each run")
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    seeds = [int(s) for s in args.seeds.split(",")]
    jobs = [(v, b, s, args.first) for s in SHIFTS for b in seeds for v in VARIANTS]
    # a fresh process per run: the patches of first_trials must not pile up in a worker
    with ProcessPoolExecutor(args.workers, max_tasks_per_child=1) as pool:
        attempts = dict(zip([job[:3] for job in jobs], pool.map(first_trials, jobs), strict=True))
    print("| base seed | joint shift [rad] | learning | frozen | learning - frozen [95% CI] | trials as unshifted "
          "(learning, frozen) |\n|---|---|---|---|---|---|")
    for b in seeds:
        for s in SHIFTS:
            learning, frozen = (np.array(attempts[(v, b, s)]) for v in VARIANTS)
            same = [int(np.sum(np.array(attempts[(v, b, s)]) == np.array(attempts[(v, b, 0.0)]))) for v in VARIANTS]
            low, high = paired_interval(learning - frozen)
            print(f"| {b} | {s:+.0e} | {learning.mean():.2f} | {frozen.mean():.2f} | "
                  f"{(learning - frozen).mean():+.2f} [{low:+.2f}, {high:+.2f}] | {same[0]}/{args.first}, "
                  f"{same[1]}/{args.first} |")


def paired_interval(differences: np.ndarray, level: float = 0.95) -> tuple[float, float]:
    """Student's t interval of the mean of paired differences."""
    half = stats.t.ppf((1 + level) / 2, len(differences) - 1) * differences.std(ddof=1) / np.sqrt(len(differences))
    return differences.mean() - half, differences.mean() + half

if __name__ == "__main__":
    main()
