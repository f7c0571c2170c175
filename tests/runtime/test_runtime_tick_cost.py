"""The run loop ticks what runs: it records the same trace as py_trees' full-tree tick while looking only at
the nodes ticked or stopped (issue 12; the timing itself is benchmarks/bench_tick_cost.py)."""

from __future__ import annotations

import json

import py_trees
from runtime_scripted import F, Outcomes, R, S, Scripted

from skilldsl.robot.kinematic import KinematicRobot
from skilldsl.runtime.loop import run

composites, decorators = py_trees.composites, py_trees.decorators


def tree():
    """Pre-emption, a retry, a halt at the time limit and a memory sequence's finished children."""
    watch = Scripted("watch", S, S, F, S, S, S, S, S, S, S, S, S, kind="condition")
    reactive = composites.Selector("react", memory=False, children=[
        composites.Sequence("guarded", memory=False, children=[
            watch, Scripted("move", R, R, R, R, R, R, R, R, R, R, R, R)]),
        Scripted("fallback move", R, R, S)])
    flaky = decorators.Retry("retry", Outcomes("flaky", F, S), num_failures=3)
    done = [Scripted(f"done {k}", S) for k in range(20)]
    return composites.Sequence("main", memory=True, children=[*done, flaky, reactive,
                                                              Scripted("forever", R)])


def trace_events(path):
    return [{k: v for k, v in json.loads(line).items() if k != "wall_time"} for line in path.read_text().splitlines()
            if json.loads(line)["event"] != "summary"]


def test_the_trace_is_the_one_of_a_full_tree_tick(tmp_path):
    fast, full = tmp_path / "fast.jsonl", tmp_path / "full.jsonl"
    run(tree(), KinematicRobot(), max_time=0.3, trace=fast)
    slow_tree = py_trees.trees.BehaviourTree(tree())
    slow_tree.add_post_tick_handler(lambda t: None)  # a caller's handler: py_trees' own tick is used
    run(slow_tree, KinematicRobot(), max_time=0.3, trace=full)
    events = trace_events(fast)
    assert events == trace_events(full)
    assert any(e["event"] == "halted" and "preempted" in e["reason"] for e in events)
    assert any(e["event"] == "halted" and "time limit" in e["reason"] for e in events)


def test_finished_children_of_a_memory_sequence_are_not_walked_at_every_tick():
    done = [Scripted(f"done {k}", S) for k in range(50)]
    root = composites.Sequence("main", memory=True, children=[*done, Scripted("forever", R)])
    walks = []
    original = done[0].iterate
    done[0].iterate = lambda *args, **kwargs: walks.append(1) or original(*args, **kwargs)
    result = run(root, KinematicRobot(), max_time=0.4)
    assert result.ticks == 21 and len(walks) <= 3  # setup, the recorder's map, the summary: not per tick


def test_a_tree_run_twice_is_recorded_by_its_own_run_only():
    root = composites.Sequence("main", memory=True, children=[Scripted("a", S), Scripted("forever", R)])
    first = run(root, KinematicRobot(), max_time=0.1)
    assert "stop" not in root.children[0].__dict__  # the run gave the nodes their stop back
    second = run(root, KinematicRobot(), max_time=0.1)
    assert first.node_status == second.node_status and first.ticks == second.ticks
