"""Cost of ``skilldsl run --live`` with nobody connected: the same POUR_DRINK episode with and without it.

Runs tasks/pour_drink.task on the PyBullet cell (scenario 1, seed 0) in pairs, plain and live (the page's
server listening on 127.0.0.1, the run's controller consulted every tick, every trace event handed to the feed,
the state sampled, the wrist images drawn and encoded), in one process, a pair's order alternating (plain first,
then live first). It prints the median wall time of each, their ratio and the median of the pairs' ratios (goal:
at most 1.05; on a loaded machine the pairs' ratio is the steadier figure, the two runs of a pair sharing the
load), the same for the process's CPU time, where the live run's time goes, and whether the traces are identical
(serving a run that nobody pauses must not change it).

    python benchmarks/bench_live.py [--repeat 5] [--max-time S]

``--max-time`` cuts every run at S seconds of robot time, for a quick check (the default runs to the end).
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from _timing import Timers  # benchmarks/ is on sys.path when a script runs

import skilldsl
from skilldsl import api
from skilldsl.live import LiveRun, RunFeed
from skilldsl.replay.series import RobotSeries
from skilldsl.runtime.control import RunController
from skilldsl.sim import PyBulletRobot

TASKS = Path(__file__).resolve().parents[1] / "tasks"


def episode(compiled, trace: Path, live: bool, max_time: float) -> tuple[float, float]:
    """Wall and CPU seconds (this process, all its threads) of one run (with ``live``: from starting the page's
    server to closing it)."""
    with PyBulletRobot("scenario1", seed=0) as robot:
        started, cpu = time.perf_counter(), time.process_time()
        if not live:
            skilldsl.run_task(compiled, robot=robot, trace=trace, max_time=max_time)
        else:
            serving = LiveRun(RunController(marked=True)).start()
            skilldsl.run_task(compiled, robot=robot, trace=trace, max_time=max_time, controller=serving.controller,
                              on_event=serving.feed.on_event, recorder=serving.feed.attach)
            serving.close()
        return time.perf_counter() - started, time.process_time() - cpu


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--max-time", type=float, default=600.0, help="robot-time limit of each run [s]")
    args = parser.parse_args()
    compiled = api.compile(api.load_task(TASKS / "pour_drink.task"))
    timers = Timers()
    timers.wrap(RunFeed, "on_event", "trace events to the feed")
    timers.wrap(RunFeed, "_wrist_image", "wrist images (detection, drawing, JPEG)")
    timers.wrap(RobotSeries, "sample", "state samples (2 Hz unwatched)")
    timers.wrap(RunController, "before_tick", "controller before each tick")
    plain, live = [], []
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        episode(compiled, folder / "warm-up.jsonl", False, args.max_time)   # loads the skills' models once
        for round_ in range(args.repeat):   # plain-live, live-plain, ...: a pair shares the machine's load
            for is_live in (False, True) if round_ % 2 == 0 else (True, False):
                name = f"{'live' if is_live else 'plain'}{round_}.jsonl"
                (live if is_live else plain).append(episode(compiled, folder / name, is_live, args.max_time))
        same = all((folder / f"plain{r}.jsonl").read_text() == (folder / f"live{r}.jsonl").read_text()
                   for r in range(args.repeat))
    print(f"pour_drink, scenario 1, seed 0, max time {args.max_time:g} s, median of {args.repeat}, nobody connected")
    for index, unit in ((0, "wall"), (1, "CPU")):
        plains, lives = [run[index] for run in plain], [run[index] for run in live]
        pairs = statistics.median(b / a for a, b in zip(plains, lives, strict=True))
        for label, runs in (("plain run", plains), ("live run", lives)):
            listed = ", ".join(f"{seconds:.2f}" for seconds in runs)
            print(f"  {label:<16} {statistics.median(runs):7.2f} s {unit:<4} ({listed})")
        print(f"  ratio ({unit})     {statistics.median(lives) / statistics.median(plains):7.3f}   "
              f"(median of the runs' pairwise ratios {pairs:.3f})")
    print(f"  traces identical {same}")
    for label, seconds in timers.seconds.items():
        print(f"  {label:<40} {seconds / args.repeat:6.3f} s per live run")


if __name__ == "__main__":
    main()
