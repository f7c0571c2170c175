"""A 1,000-node task: parse + validate + compile time, and the tick cost of the compiled tree against the
same tree built by hand with py_trees (goal: within 10%).

    python benchmarks/bench_compile.py [--blocks 100] [--ticks 300] [--repeats 7]

Each block of the task is ten nodes::

    fallback reactive {                       # py_trees Selector(memory=False)
        condition bb.done_K == 1              # CheckBlackboardVariableValue
        sequence memory {                     # Sequence(memory=True)
            set bb.count_K = 0                # SetBlackboardVariable
            retry(2) { condition bb.count_K < 5 }           # Retry + check
            invert { condition bb.count_K > 10 }            # Inverter + check
            force_success { condition bb.count_K == 3 }     # FailureIsSuccess + check
        }
    }

so every tick runs every node once (done_K is never set: the first check fails). Tick cost is the median
over ``repeats`` runs of ``ticks`` BehaviourTree.tick() calls, the two trees measured alternately in the
same process with the blackboard activity stream off.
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

BLOCK = """\
    fallback reactive {{
      condition bb.done_{k} == 1
      sequence memory {{
        set bb.count_{k} = 0
        retry(2) {{ condition bb.count_{k} < 5 }}
        invert {{ condition bb.count_{k} > 10 }}
        force_success {{ condition bb.count_{k} == 3 }}
      }}
    }}
"""


def task_text(blocks: int) -> str:
    body = "".join(BLOCK.format(k=k) for k in range(blocks))
    return f"task bench\ntree {{\n  sequence memory {{\n{body}  }}\n}}\n"


def by_hand(blocks: int) -> py_trees.behaviour.Behaviour:
    """The same tree from py_trees' own composites, decorators and blackboard behaviours."""
    b, c, d = py_trees.behaviours, py_trees.composites, py_trees.decorators

    def check(key, op, value):
        return b.CheckBlackboardVariableValue(f"{key}", py_trees.common.ComparisonExpression(key, value, op))

    children = []
    for k in range(blocks):
        count = f"count_{k}"
        sequence = c.Sequence("sequence", memory=True, children=[
            b.SetBlackboardVariable(f"set {count}", count, 0, overwrite=True),
            d.Retry("retry", check(count, operator.lt, 5), num_failures=2),
            d.Inverter("invert", check(count, operator.gt, 10)),
            d.FailureIsSuccess("force_success", check(count, operator.eq, 3)),
        ])
        children.append(c.Selector("fallback", memory=False, children=[check(f"done_{k}", operator.eq, 1),
                                                                        sequence]))
    return c.Sequence("sequence", memory=True, children=children)


def tick_cost(tree: py_trees.trees.BehaviourTree, ticks: int) -> float:
    start = time.perf_counter()
    for _ in range(ticks):
        tree.tick()
    return (time.perf_counter() - start) / ticks


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--blocks", type=int, default=100)
    parser.add_argument("--ticks", type=int, default=300)
    parser.add_argument("--repeats", type=int, default=7)
    args = parser.parse_args()

    folder = Path(tempfile.mkdtemp())
    path = folder / "bench.task"
    path.write_text(task_text(args.blocks))
    loads, compiles = [], []
    for _ in range(args.repeats):
        start = time.perf_counter()
        task = load_task(path)
        loads.append(time.perf_counter() - start)
        start = time.perf_counter()
        compiled = compile_task_ast(task)
        compiles.append(time.perf_counter() - start)
    py_trees.blackboard.Blackboard.disable_activity_stream()

    ours = compiled.tree
    ours.setup(context=compiled.context(KinematicRobot()))
    theirs = py_trees.trees.BehaviourTree(by_hand(args.blocks))
    theirs.setup()
    n_ours = sum(1 for _ in ours.root.iterate())
    n_theirs = sum(1 for _ in theirs.root.iterate())
    for tree in (ours, theirs):  # warm up, and check that both trees do the same thing
        tree.tick()
        assert tree.root.status == py_trees.common.Status.SUCCESS, tree.root.status
    ours_times, theirs_times = [], []
    for _ in range(args.repeats):
        ours_times.append(tick_cost(ours, args.ticks))
        theirs_times.append(tick_cost(theirs, args.ticks))
    ours_tick, theirs_tick = statistics.median(ours_times), statistics.median(theirs_times)

    print(f"task: {n_ours} nodes compiled ({n_theirs} in the hand-built py_trees tree), "
          f"{len(path.read_text().splitlines())} lines")
    print(f"parse + validate: {statistics.median(loads) * 1e3:8.1f} ms   (median of {args.repeats})")
    print(f"compile:          {statistics.median(compiles) * 1e3:8.1f} ms")
    print(f"tick, compiled:   {ours_tick * 1e3:8.3f} ms")
    print(f"tick, by hand:    {theirs_tick * 1e3:8.3f} ms")
    print(f"ratio compiled / by hand: {ours_tick / theirs_tick:.3f} (goal <= 1.10)")


if __name__ == "__main__":
    main()
