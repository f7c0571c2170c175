"""What writing the trace as the run goes costs: a chatty run's tick with its trace written at every event (what
skilldsl does: an unbuffered file, one ``write`` per line), flushed after every tick, and written like before
(buffered, renamed into place at the end), side by side in one process, against the same run without a trace.

    python benchmarks/bench_trace_flush.py [--writes 50] [--ticks 500] [--repeats 5]

The task writes ``--writes`` blackboard entries at every tick (a reactive sequence of ``set`` leaves, each ending
every tick): per tick, one ``blackboard`` and one ``status`` event per leaf - far chattier than a task's trace
(tasks/pour_drink.task writes 10 lines in 2,041 ticks). Per tick: the median over ``repeats`` of whole
``skilldsl.runtime.loop.run`` calls on the kinematic robot, divided by their ticks.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

import skilldsl.runtime.loop as loop
from skilldsl.api import compile as compile_task
from skilldsl.lang.loader import load_task
from skilldsl.robot.kinematic import KinematicRobot
from skilldsl.runtime.trace import TraceSink


def chatty_task(writes: int) -> str:
    sets = "".join(f"      set bb.k_{k} = {k}\n" for k in range(writes))
    return (f"task chatty\ntree {{\n  sequence memory {{\n    sequence reactive {{\n{sets}      wait(1000 s)\n"
            "    }\n  }\n}\n")


class EveryTick(TraceSink):
    """Buffered, flushed after every tick (the loop's ``flush``)."""

    BUFFERING = -1


class AtTheEnd(TraceSink):
    """Buffered and never flushed before the end: the cost of the former trace (a temporary file renamed into
    place), less the rename."""

    BUFFERING = -1

    def flush(self):
        pass


def per_tick(path: Path, sink: type[TraceSink] | None, ticks: int, folder: Path) -> float:
    loop.TraceSink = sink or TraceSink
    compiled = compile_task(load_task(path))
    started = time.perf_counter()
    result = loop.run(compiled.tree, compiled.context(KinematicRobot()), max_time=ticks / 50,
                      trace=None if sink is None else folder / "t.jsonl")
    return (time.perf_counter() - started) / result.ticks


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--writes", type=int, default=50, help="blackboard writes per tick")
    parser.add_argument("--ticks", type=int, default=500)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    folder = Path(tempfile.mkdtemp())
    path = folder / "chatty.task"
    path.write_text(chatty_task(args.writes))
    variants = {"no trace": None, "at the end (before)": AtTheEnd, "after every tick": EveryTick,
                "every event (now)": TraceSink}
    times = {name: [] for name in variants}
    for _ in range(args.repeats):   # interleaved, so that the machine's load falls on every variant alike
        for name, sink in variants.items():
            times[name].append(per_tick(path, sink, args.ticks, folder))
    loop.TraceSink = TraceSink
    lines = len((folder / "t.jsonl").read_text().splitlines())
    print(f"{args.writes} blackboard writes per tick, {args.ticks} ticks ({lines} trace lines), median of "
          f"{args.repeats} runs")
    before = statistics.median(times["at the end (before)"])
    for name, values in times.items():
        median = statistics.median(values)
        print(f"  {name:24} {median * 1e3:7.3f} ms per tick   x{median / before:.3f} of 'at the end'")


if __name__ == "__main__":
    main()
