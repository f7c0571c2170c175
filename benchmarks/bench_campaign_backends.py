"""Campaign throughput of the two backends: the local process pool and Ray, same campaign, same machine.

The campaign is the generalisation campaign of tasks/examples/sequence.task (its REACH skill, the DMP
encoder, ``--trials`` trials on random scenes; each trial a real scored episode on the PyBullet cell). It
runs once on a process pool of ``--workers`` workers and once as Ray tasks on a local Ray cluster of as many
CPUs, started beforehand (its start-up is printed apart: a campaign on a cluster finds it running). Prints
episodes per minute of each, their ratio (goal: Ray's overhead <= 10%, i.e. ray/local >= 0.90) and checks
that the outcomes are equal episode by episode.

    python benchmarks/bench_campaign_backends.py [--trials 8] [--workers 2]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TASK = ROOT / "tasks" / "examples" / "sequence.task"
TIMING = ("wall_time", "episode_wall_time")


def campaign(trials: int):
    """The specs and episode function of the benchmark's campaign (models trained here, before timing)."""
    from skilldsl.evaluation import Settings, Target, load_builtin_campaigns
    from skilldsl.evaluation.campaign import campaigns
    from skilldsl.evaluation.episode import prepare_models

    load_builtin_campaigns()
    generalisation = campaigns()["generalisation"]
    target = Target(str(TASK))
    prepare_models(target.load(), ("dmp",), progress=False)
    return generalisation.build(target, Settings(("dmp",), trials=trials)), generalisation.episode


def timed(specs, episode, **backend) -> tuple[float, list[dict]]:
    from skilldsl.evaluation import run_campaign

    start = time.perf_counter()
    outcomes = run_campaign(specs, episode, progress=False, **backend)
    return time.perf_counter() - start, outcomes


def untimed(outcomes: list[dict]) -> list[dict]:
    return [{k: v for k, v in o.items() if k not in TIMING} for o in outcomes]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=8, help="episodes of the campaign (default 8)")
    parser.add_argument("--workers", type=int, default=2, help="pool workers and Ray CPUs (default 2)")
    args = parser.parse_args()
    from skilldsl.evaluation.ray_backend import local_cluster

    specs, episode = campaign(args.trials)
    local_seconds, local = timed(specs, episode, workers=args.workers)
    start = time.perf_counter()
    with local_cluster(args.workers):
        startup = time.perf_counter() - start
        ray_seconds, on_ray = timed(specs, episode, backend="ray", workers=args.workers)
    rate = {name: 60.0 * len(specs) / seconds for name, seconds in (("local", local_seconds), ("ray", ray_seconds))}
    print(f"{len(specs)} episodes, {args.workers} workers")
    print(f"local pool: {local_seconds:7.1f} s  {rate['local']:6.1f} episodes/min")
    print(f"ray:        {ray_seconds:7.1f} s  {rate['ray']:6.1f} episodes/min  "
          f"(cluster start-up {startup:.1f} s, not counted)")
    print(f"ray / local throughput: {rate['ray'] / rate['local']:.3f}  (goal >= 0.90)")
    same = untimed(local) == untimed(on_ray)
    print(f"outcomes equal episode by episode: {same}")
    if not same:
        raise SystemExit(1)


if __name__ == "__main__":
    main()
