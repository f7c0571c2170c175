"""Campaign throughput of the two backends: the local process pool and Ray, same campaign, same machine.

The campaign is the PICK trials of the generalisation campaign of tasks/pour_drink.task (the study's Table V:
the DMP encoder, ``--trials`` trials on random scenes, each a real scored episode on the PyBullet cell of
about 2 s of CPU). It
runs once as ``skilldsl eval --workers N`` does (a process pool of N workers) and once as ``skilldsl eval
--backend ray --workers N`` does (a local Ray cluster of N CPUs, started and stopped by the campaign), and
checks that the outcomes are equal episode by episode.

Like for like, two ways, both printed:

- *whole campaign*: from the call to the last outcome, start-up included on both sides (the pool spawns its
  workers, which import skilldsl; Ray starts its cluster, whose workers import skilldsl on their first
  episode): what one command costs on one machine.
- *steady state* (the goal's figure): episodes per minute once the workers are warm: the slope of the
  completions after the first wave (the N-th completion on; the first wave is where both backends pay
  their start-up), fitted by least squares, so that workers finishing out of step do not bias it as a
  first-to-last count would. A cluster outlives a campaign and a full campaign is ~1,500 episodes, so what
  matters is the rate once the workers are warm.

Goal: Ray's overhead <= 10%, i.e. steady-state ray/local >= 0.90. The models are trained before timing.
``--task FILE [--skill NAME]`` runs another task's generalisation campaign (``--task
tasks/examples/sequence.task`` without ``--skill``: REACH's half-second episodes, where Ray's per-episode
cost shows most).

    python benchmarks/bench_campaign_backends.py [--trials 48] [--workers 2] [--task FILE [--skill NAME]]
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TASK = ROOT / "tasks" / "pour_drink.task"
SKILL = "pick"
TIMING = ("wall_time", "episode_wall_time")


def campaign(trials: int, task: Path = TASK, skill: str | None = SKILL):
    """The specs and episode function of the benchmark's campaign (models trained here, before timing)."""
    from skilldsl.evaluation import Settings, Target
    from skilldsl.evaluation.campaign import campaigns
    from skilldsl.evaluation.episode import prepare_models

    generalisation = campaigns()["generalisation"]
    target = Target(str(task))
    if skill is not None:
        folder = (Path(task).resolve().parent / target.load().skill(skill).path).resolve()   # relative to the task
        target = Target(str(task), skill, str(folder))
    prepare_models(target.load(), ("dmp",), progress=False)
    return generalisation.build(target, Settings(("dmp",), trials=trials)), generalisation.episode


def timed(specs, episode, **backend) -> tuple[float, list[float], list[dict]]:
    """Seconds of the whole campaign, the time of each completion after its start, and the outcomes."""
    from skilldsl.evaluation import episode_log, run_campaign

    completions: list[float] = []
    append = episode_log.EpisodeLog.append

    def recorded(log, outcome):
        completions.append(time.perf_counter() - start)
        return append(log, outcome)

    episode_log.EpisodeLog.append = recorded
    try:
        start = time.perf_counter()
        outcomes = run_campaign(specs, episode, progress=False, **backend)
        return time.perf_counter() - start, completions, outcomes
    finally:
        episode_log.EpisodeLog.append = append


def per_minute(episodes: int, seconds: float) -> float:
    return 60.0 * episodes / seconds


def untimed(outcomes: list[dict]) -> list[dict]:
    return [{k: v for k, v in o.items() if k not in TIMING} for o in outcomes]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=48, help="episodes of the campaign (default 48)")
    parser.add_argument("--workers", type=int, default=2, help="pool workers and Ray CPUs (default 2)")
    parser.add_argument("--task", type=Path, default=TASK, help="task whose generalisation campaign runs")
    parser.add_argument("--skill", help="only this skill's trials (default: pick for the default task, else "
                                        "every skill the task calls)")
    args = parser.parse_args()
    if args.trials < args.workers + 2:
        parser.error("--trials must exceed --workers by 2 or more (the steady state starts after the first wave)")
    skill = args.skill if args.skill or args.task != TASK else SKILL
    specs, episode = campaign(args.trials, args.task, skill)
    runs = {"local pool": timed(specs, episode, workers=args.workers),
            "ray": timed(specs, episode, backend="ray", workers=args.workers)}
    n, wave = len(specs), args.workers
    print(f"{n} episodes, {args.workers} workers; episodes/min (seconds)")
    print(f"{'backend':<12} {'whole campaign':>22} {'steady state':>13} {'first wave':>11}")
    rates = {}
    for name, (seconds, completions, _) in runs.items():
        after_start = completions[wave - 1:]
        slope = statistics.linear_regression(after_start, range(len(after_start))).slope   # episodes per second
        rates[name] = per_minute(n, seconds), 60.0 * slope
        print(f"{name:<12} {rates[name][0]:10.1f} ({seconds:7.1f} s) {rates[name][1]:13.1f} "
              f"{completions[wave - 1]:9.1f} s")
    whole, steady = (rates["ray"][i] / rates["local pool"][i] for i in (0, 1))
    print(f"ray / local throughput: whole campaign {whole:.3f}, steady state {steady:.3f} (goal >= 0.90)")
    same = untimed(runs["local pool"][2]) == untimed(runs["ray"][2])
    print(f"outcomes equal episode by episode: {same}")
    if not same:
        raise SystemExit(1)


if __name__ == "__main__":
    main()
