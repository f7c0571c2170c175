"""Campaign episodes under the cell's physics and under other physics, side by side in one process.

Table V's trials (the generalisation campaign: PICK, PLACE, POUR) and Table VI's episodes (the task campaign:
study, random and disturbed scenes, both task variants), built by the campaigns' own ``build`` on the dev split
and run through their own episode functions, each episode once with the robots built as shipped and once with
the ``RobotConfig`` settings of ``--against`` (by default :data:`bench_physics_settings.BEFORE_ISSUE_29`: 10
solver iterations, one joint pass, rolling friction, finger contacts with a welded object, 640x480 wrist
images), alternately, with one thread per native pool as campaigns run. Prints per episode the process CPU
time of each (the steadier figure on a loaded machine) and both outcomes, then per campaign the ratio of the
summed CPU times: what the campaign's episodes cost as shipped against the other settings::

    python benchmarks/bench_physics_campaigns.py [--encoders dmp gmr] [--trials 2] [--scenes 2] [--disturbed 1]
        [--every N] [--against objects_sleep=true ...]
"""

from __future__ import annotations

import argparse
import contextlib
import os
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_physics_settings import BEFORE_ISSUE_29  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


@contextlib.contextmanager
def physics_with(other: dict):
    """Every robot built meanwhile (campaign cells build theirs with ``RobotConfig.for_arm``) gets the settings
    ``other`` on top of its own."""
    from skilldsl.sim.robot import RobotConfig

    original = RobotConfig.__dict__["for_arm"]

    def for_arm(cls, description, **settings):
        return original.__func__(cls, description, **{**other, **settings})

    RobotConfig.for_arm = classmethod(for_arm)
    try:
        yield
    finally:
        RobotConfig.for_arm = original


def episode_specs(encoders: tuple[str, ...], trials: int, scenes: int, disturbed: int) -> list[tuple[str, dict]]:
    """(campaign, spec) of the generalisation trials and the task episodes, dev split."""
    from skilldsl.evaluation import Settings, Target, campaigns, load_builtin_campaigns

    load_builtin_campaigns()
    registry, pour = campaigns(), Target(str(ROOT / "tasks" / "pour_drink.task"))
    generalisation = registry["generalisation"].build(pour, Settings(encoders, trials=trials, split="dev"))
    task = registry["task"].build(pour, Settings(encoders, scenes=scenes, disturbed=disturbed, split="dev"))
    return [("generalisation", s.to_dict()) for s in generalisation] + [("task", s.to_dict()) for s in task]


def run(campaign: str, spec: dict) -> tuple[dict, float]:
    """The episode's outcome and its process CPU time [s]."""
    from skilldsl.evaluation import campaigns

    start = time.process_time()
    outcome = campaigns()[campaign].episode(spec)
    return outcome, time.process_time() - start


def verdict(outcome: dict) -> str:
    if outcome.get("status") == "error":
        return f"error: {outcome.get('error')}"
    text = "success" if outcome.get("success") else f"failure ({outcome.get('reason', '')[:40]})"
    return text + (", false success" if outcome.get("false_success") else "")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--encoders", nargs="+", default=["dmp", "gmr"])
    parser.add_argument("--trials", type=int, default=2, help="generalisation trials per skill and encoder")
    parser.add_argument("--scenes", type=int, default=2, help="random scenes of the task campaign")
    parser.add_argument("--disturbed", type=int, default=1, help="disturbed scenes of the task campaign")
    parser.add_argument("--every", type=int, default=1, help="run every N-th of those episodes")
    parser.add_argument("--against", nargs="+", metavar="NAME=VALUE",
                        help="RobotConfig settings of the other robots (default: the physics before issue 29)")
    args = parser.parse_args()
    other, label = (settings_of(args.against), " ".join(args.against)) if args.against else (BEFORE_ISSUE_29,
                                                                                              "before issue 29")
    specs = episode_specs(tuple(args.encoders), args.trials, args.scenes, args.disturbed)[::args.every]
    from skilldsl.evaluation.threads import one_thread

    with one_thread():
        compare(specs, other, label)


def usage_error(message: str) -> None:
    """Exit with status 2 and ``message``, as argparse does for a bad argument."""
    print(f"{Path(sys.argv[0]).name}: error: {message}", file=sys.stderr)
    raise SystemExit(2)


def settings_of(pairs: list[str]) -> dict:
    """``NAME=VALUE`` pairs as RobotConfig settings (values read as YAML: true, 10, 0.005)."""
    import yaml

    settings = {}
    for pair in pairs:
        name, separator, value = pair.partition("=")
        if not separator:
            usage_error(f"expected NAME=VALUE, got {pair!r}")
        settings[name] = yaml.safe_load(value)
    return settings


def compare(specs: list[tuple[str, dict]], other: dict, label: str) -> None:
    run(*specs[0])                                       # warm-up: imports, models, mesh files
    print(f"load average {' '.join(f'{v:.1f}' for v in os.getloadavg())}, {os.cpu_count()} CPUs; "
          f"{len(specs)} episodes, each as shipped and with {label}, alternately\n")
    print(f"| campaign | episode | CPU as shipped [s] | CPU with {label} [s] | ratio | as shipped | with {label} |\n"
          "|---|---|---:|---:|---:|---|---|")
    totals: dict[str, list[float]] = {}
    for index, (campaign, spec) in enumerate(specs):
        now, now_cpu = run(campaign, spec)
        with physics_with(other):
            then, then_cpu = run(campaign, spec)
        options = spec.get("options", {})
        name = " ".join(str(v) for v in (options.get("skill") or options.get("variant"), spec.get("encoder"),
                                         options.get("scene_name") or options.get("trial")) if v is not None)
        print(f"| {campaign} | {name or index} | {now_cpu:.2f} | {then_cpu:.2f} | {now_cpu / then_cpu:.2f} | "
              f"{verdict(now)} | {verdict(then)} |", flush=True)
        sums = totals.setdefault(campaign, [0.0, 0.0])
        sums[0], sums[1] = sums[0] + now_cpu, sums[1] + then_cpu
    for campaign, (now_cpu, then_cpu) in totals.items():
        print(f"{campaign}: {now_cpu:.1f} s CPU as shipped, {then_cpu:.1f} s with {label}: ratio "
              f"{now_cpu / then_cpu:.2f} (with {label}: {now_cpu / then_cpu:.2f}x as fast)")

if __name__ == "__main__":
    main()
