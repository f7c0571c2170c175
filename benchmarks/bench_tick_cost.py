"""Tick cost against tree size: a memory composite should cost what its running branch costs, a reactive one
what its children cost, in both cases close to the same tree built by hand with py_trees.

    python benchmarks/bench_tick_cost.py [--memory 5000] [--reactive 1000] [--ticks 200] [--repeats 5]

Two trees, each written as a task, compiled, and also built by hand from py_trees' own behaviours:

- memory: ``sequence memory { set bb.k_0 = 0 ... set bb.k_{N-2} = 0  wait(100 s) }``: after the first tick
  only the wait runs (by hand: SetBlackboardVariable leaves and a Running leaf);
- reactive: ``sequence memory { set bb.x = 0  sequence reactive { condition bb.x < 5 (N - 2 times)
  wait(100 s) } }``: every tick re-checks every condition (by hand: CheckBlackboardVariableValue).

Per tick: the median over ``repeats`` of ``ticks`` ticks after the first, measured three ways: the hand-built
tree's ``BehaviourTree.tick()``, the compiled tree's, and a whole ``skilldsl.runtime.loop.run`` (trace recorder,
blackboard activity, robot clock: what a task run pays), divided by its ticks.
"""

from __future__ import annotations

import argparse
import operator
import statistics
import tempfile
import time
from pathlib import Path

import py_trees

from skilldsl.api import compile as compile_task_ast
from skilldsl.lang.loader import load_task
from skilldsl.robot.kinematic import KinematicRobot
from skilldsl.runtime.loop import run


def memory_task(n: int) -> str:
    sets = "".join(f"    set bb.k_{k} = 0\n" for k in range(n - 2))
    return f"task memory\ntree {{\n  sequence memory {{\n{sets}    wait(100 s)\n  }}\n}}\n"


def reactive_task(n: int) -> str:
    checks = "".join("      condition bb.x < 5\n" for _ in range(n - 4))
    return (f"task reactive\ntree {{\n  sequence memory {{\n    set bb.x = 0\n    sequence reactive {{\n{checks}"
            "      wait(100 s)\n    }\n  }\n}\n")


def memory_by_hand(n: int) -> py_trees.behaviour.Behaviour:
    b = py_trees.behaviours
    children = [b.SetBlackboardVariable(f"set k_{k}", f"k_{k}", 0, overwrite=True) for k in range(n - 2)]
    return py_trees.composites.Sequence("sequence", memory=True, children=[*children, b.Running("wait")])


def reactive_by_hand(n: int) -> py_trees.behaviour.Behaviour:
    b = py_trees.behaviours
    checks = [b.CheckBlackboardVariableValue("x < 5", py_trees.common.ComparisonExpression("x", 5, operator.lt))
              for _ in range(n - 4)]
    inner = py_trees.composites.Sequence("sequence", memory=False, children=[*checks, b.Running("wait")])
    return py_trees.composites.Sequence("sequence", memory=True, children=[
        b.SetBlackboardVariable("set x", "x", 0, overwrite=True), inner])


def bare_tick(tree: py_trees.trees.BehaviourTree, ticks: int) -> float:
    tree.tick()  # the first tick runs the memory sequence's finished children once
    start = time.perf_counter()
    for _ in range(ticks):
        tree.tick()
    return (time.perf_counter() - start) / ticks


class StampedRobot(KinematicRobot):
    """The kinematic robot noting the wall time of each ``advance``: the run loop calls it once per tick."""

    def __init__(self):
        super().__init__()
        self.stamps: list[float] = []

    def advance(self, dt: float) -> None:
        self.stamps.append(time.perf_counter())
        super().advance(dt)


def runtime_tick(compiled, ticks: int) -> float:
    """Median wall time between two ticks of ``skilldsl.runtime.loop.run`` (50 Hz robot clock), the first tick
    left out: everything a task run pays per tick (trace recorder, blackboard activity, robot clock)."""
    robot = StampedRobot()
    run(compiled.tree, compiled.context(robot), tick_hz=50, max_time=(ticks + 1) / 50)
    return statistics.median(b - a for a, b in zip(robot.stamps[1:], robot.stamps[2:], strict=False))


def measure(name: str, text: str, by_hand, n: int, ticks: int, repeats: int) -> None:
    path = Path(tempfile.mkdtemp()) / f"{name}.task"
    path.write_text(text)
    compiled = compile_task_ast(load_task(path))
    ours = compiled.tree
    py_trees.blackboard.Blackboard.disable_activity_stream()
    ours.setup(context=compiled.context(KinematicRobot()))
    theirs = py_trees.trees.BehaviourTree(by_hand(n))
    theirs.setup()
    nodes = sum(1 for _ in ours.root.iterate())
    assert nodes == sum(1 for _ in theirs.root.iterate()) == n, nodes
    hand, tree, whole = [], [], []
    for _ in range(repeats):
        hand.append(bare_tick(theirs, ticks))
        tree.append(bare_tick(ours, ticks))
        whole.append(runtime_tick(compile_task_ast(load_task(path)), ticks))  # a fresh tree: run() starts it
    hand_ms, tree_ms, whole_ms = (statistics.median(t) * 1e3 for t in (hand, tree, whole))
    print(f"{name:8} {n:6d} nodes  by hand {hand_ms:7.3f} ms   compiled {tree_ms:7.3f} ms "
          f"(ratio {tree_ms / hand_ms:.2f})   runtime.run {whole_ms:7.3f} ms (ratio {whole_ms / hand_ms:.2f})")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--memory", type=int, default=5000, help="nodes of the memory tree")
    parser.add_argument("--reactive", type=int, default=1000, help="nodes of the reactive tree")
    parser.add_argument("--ticks", type=int, default=200)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    print("per tick, median of", args.repeats, "runs of", args.ticks, "ticks")
    measure("memory", memory_task(args.memory), memory_by_hand, args.memory, args.ticks, args.repeats)
    measure("reactive", reactive_task(args.reactive), reactive_by_hand, args.reactive, args.ticks, args.repeats)


if __name__ == "__main__":
    main()
