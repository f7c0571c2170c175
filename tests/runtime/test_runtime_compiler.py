"""AST -> py_trees: each construct becomes the documented py_trees class with its options, and compiled
trees behave per Table I. ASTs are built directly (literal expressions only) so these tests need no parser."""

import json

import numpy as np
import py_trees
import pytest
from runtime_scripted import F, Outcomes, R, S, Scripted

from skilldsl import nodes
from skilldsl.compiler.tree import compile_task
from skilldsl.lang import ast
from skilldsl.lang.errors import TaskError
from skilldsl.robot import MotionStatus
from skilldsl.robot.kinematic import KinematicRobot
from skilldsl.runtime.loop import run


def num(value, unit=None):
    return ast.Number(value, unit)


def act(name):
    return ast.ActionCall(name)


def compile_tree(tree, actions=None, **task):
    return compile_task(ast.Task("t", tree=tree, **task), actions=actions or {}, predicates={})


def scripted_actions(**leaves):
    """Action factories returning the given (pre-built) scripted leaves, so tests can inspect them."""
    return {name: (lambda leaf=leaf: leaf) for name, leaf in leaves.items()}


def test_composites_map_to_py_trees_classes_with_their_memory():
    tree = ast.Sequence((ast.Fallback((act("a"), act("b")), memory=False), act("c")), name="main")
    leaves = {k: Scripted(k, S) for k in "abc"}
    root = compile_tree(tree, scripted_actions(**leaves)).root
    assert isinstance(root, py_trees.composites.Sequence) and root.memory and root.name == "main"
    fallback = root.children[0]
    assert isinstance(fallback, py_trees.composites.Selector) and not fallback.memory
    assert fallback.children == [leaves["a"], leaves["b"]]


def test_parallel_policies():
    kids = (act("a"), act("b"), act("c"))
    leaves = {k: (lambda k=k: Scripted(k, S)) for k in "abc"}
    every = compile_tree(ast.Parallel(kids, policy="all"), leaves).root
    assert isinstance(every, nodes.ThresholdParallel) and (every.policy.success, every.policy.failure) == (3, 1)
    one = compile_tree(ast.Parallel(kids, policy="one"), leaves).root
    assert isinstance(one, nodes.ThresholdParallel) and (one.policy.success, one.policy.failure) == (1, 3)
    some = compile_tree(ast.Parallel(kids, policy="threshold", success=num(2), failure=num(1)), leaves).root
    assert (some.policy.success, some.policy.failure) == (2, 1)
    with pytest.raises(TaskError, match="exceeds"):
        compile_tree(ast.Parallel(kids, policy="threshold", success=num(4)), leaves)


def test_decorators_map_to_py_trees_decorators():
    leaves = {"a": lambda: Scripted("a", S)}
    cases = [(ast.Retry(act("a"), times=num(3)), py_trees.decorators.Retry, "num_failures", 3),
             (ast.Repeat(act("a"), times=num(2)), py_trees.decorators.Repeat, "num_success", 2),
             (ast.Timeout(act("a"), seconds=num(500, "ms")), nodes.RobotClockTimeout, "duration", 0.5),
             (ast.Invert(act("a")), py_trees.decorators.Inverter, None, None),
             (ast.ForceSuccess(act("a")), py_trees.decorators.FailureIsSuccess, None, None),
             (ast.ForceFailure(act("a")), py_trees.decorators.SuccessIsFailure, None, None)]
    for tree, cls, attribute, value in cases:
        root = compile_tree(tree, leaves).root
        assert type(root) is cls
        if attribute:
            assert getattr(root, attribute) == pytest.approx(value)


@pytest.mark.parametrize("times", [num(0), num(1.5), ast.Bool(True)])
def test_bad_counts_are_diagnostics(times):
    with pytest.raises(TaskError, match="retry count"):
        compile_tree(ast.Retry(act("a"), times=times), scripted_actions(a=Scripted("a", S)))


def test_guard_is_a_reactive_sequence_that_halts_the_child_when_the_condition_turns_false():
    condition, child = Scripted("ok", S, S, F, kind="condition"), Scripted("work", R)
    tree = ast.Guard(act("work"), condition=act("ok"))
    compiled = compile_tree(tree, scripted_actions(ok=condition, work=child))
    assert isinstance(compiled.root, py_trees.composites.Sequence) and not compiled.root.memory
    result = run(compiled.tree, compiled.context(KinematicRobot()), max_time=1.0)
    assert result.status == "FAILURE" and result.ticks == 3 and child.halts == 1


def test_compiled_retry_of_a_fallback_follows_table_one():
    first, second = Outcomes("first", F), Outcomes("second", F, F, S)
    tree = ast.Retry(ast.Fallback((act("first"), act("second"))), times=num(3))
    compiled = compile_tree(tree, scripted_actions(first=first, second=second))
    result = run(compiled.tree, compiled.context(KinematicRobot()), max_time=1.0)
    assert result.status == "SUCCESS" and (first.runs, second.runs) == (3, 3)


def test_unknown_action_and_missing_subtree_are_reported_together():
    tree = ast.Sequence((act("nope"), ast.SubtreeCall("missing")))
    with pytest.raises(TaskError) as error:
        compile_tree(tree, {"nop": lambda: Scripted("x", S)})
    messages = [d.message for d in error.value.diagnostics]
    assert any("unknown action 'nope'" in m for m in messages) and any("missing" in m for m in messages)
    assert any(d.hint and "nop" in d.hint for d in error.value.diagnostics)


def test_wait_runs_on_the_robot_clock():
    compiled = compile_tree(ast.Wait(num(1.5, "s")))
    result = run(compiled.tree, compiled.context(KinematicRobot()), tick_hz=10)
    assert result.status == "SUCCESS" and result.duration == pytest.approx(1.5)


def test_timeout_halting_a_motion_stops_the_robot(tmp_path):
    start = {"position": [0.6, 0.3, 0.2], "rpy_deg": [180, 0, 0]}
    robot = KinematicRobot({"start": start})
    compiled = compile_tree(ast.Timeout(ast.MoveHome(), seconds=num(0.3)))
    trace = tmp_path / "trace.jsonl"
    result = run(compiled.tree, compiled.context(robot), trace=trace)
    assert result.status == "FAILURE"
    assert robot.motion().status is MotionStatus.IDLE
    frozen = robot.tcp_pose()
    assert 1e-3 < np.linalg.norm(frozen.position - np.array(start["position"])) < 0.2  # moved, then stopped
    robot.advance(1.0)
    assert robot.tcp_pose() == frozen
    events = [json.loads(line) for line in trace.read_text().splitlines()]
    halted = [e for e in events if e["event"] == "halted"]
    assert halted and halted[0]["node"].endswith("/home") and "timed out after 0.3 s" in halted[0]["reason"]
    assert halted[0]["t"] == pytest.approx(0.3)
    assert result.outcomes[-1].status == "HALTED" and result.outcomes[-1].node.endswith("/home")


def test_move_home_reaches_home_and_gripper_commands_move_the_fingers():
    robot = KinematicRobot({"start": {"position": [0.4, 0.2, 0.3], "rpy_deg": [180, 0, 30]}})
    tree = ast.Sequence((ast.Gripper("close"), ast.MoveHome(duration=num(1.0)), ast.Gripper("open")))
    compiled = compile_tree(tree)
    result = run(compiled.tree, compiled.context(robot))
    assert result.status == "SUCCESS"
    distance, angle = robot.tcp_pose().distance_to(robot.home_pose)
    assert distance < 1e-9 and angle < 1e-6 and robot.gripper_opening() == 1.0
    assert [o.node.split("/")[-1] for o in result.outcomes] == ["gripper close", "home", "gripper open"]
    assert result.outcomes[1].end - result.outcomes[1].start == pytest.approx(1.0, abs=0.021)


def test_trace_records_status_changes_blackboard_writes_and_a_summary(tmp_path):
    tree = ast.Sequence((ast.SetBlackboard("count", num(3)), ast.Wait(num(0.1))), name="main")
    compiled = compile_tree(tree)
    trace = tmp_path / "t.jsonl"
    result = run(compiled.tree, compiled.context(KinematicRobot()), trace=trace)
    events = [json.loads(line) for line in trace.read_text().splitlines()]
    assert events[0]["event"] == "start" and events[-1]["event"] == "summary"
    assert events[-1]["status"] == "SUCCESS" == result.status and events[-1]["ticks"] == result.ticks
    writes = [e for e in events if e["event"] == "blackboard"]
    assert [(w["key"], w["value"]) for w in writes] == [("/count", 3)]
    changes = [(e["node"], e["from"], e["to"]) for e in events if e["event"] == "status"]
    assert ("main/set count", "INVALID", "SUCCESS") in changes
    assert ("main/wait 0.1 s", "INVALID", "RUNNING") in changes
    assert ("main/wait 0.1 s", "RUNNING", "SUCCESS") in changes
    assert changes[-1] == ("main", "RUNNING", "SUCCESS")
    times = [e["t"] for e in events]
    assert times == sorted(times) and times[-1] == pytest.approx(0.1)


def test_without_a_trace_the_blackboard_keeps_no_activity_log():
    tree = ast.Sequence((ast.SetBlackboard("count", num(3)), ast.Wait(num(0.1))), name="main")
    compiled = compile_tree(tree)
    streams = []
    result = run(compiled.tree, compiled.context(KinematicRobot()),
                 monitor=lambda t: streams.append(py_trees.blackboard.Blackboard.activity_stream))
    assert result.status == "SUCCESS" and streams and set(streams) == {None}
    assert py_trees.blackboard.Blackboard.storage["/count"] == 3


def test_interrupt_halts_the_tree_and_reraises(tmp_path):
    robot = KinematicRobot({"start": {"position": [0.6, 0.3, 0.2], "rpy_deg": [180, 0, 0]}})

    class Interrupting(nodes.Leaf):
        def update(self):
            if self.robot.time > 0.2:
                raise KeyboardInterrupt
            return R

    tree = ast.Parallel((ast.MoveHome(duration=num(2.0)), act("stopper")), policy="all")
    compiled = compile_tree(tree, {"stopper": lambda: Interrupting("stopper")})
    trace = tmp_path / "t.jsonl"
    with pytest.raises(KeyboardInterrupt):
        run(compiled.tree, compiled.context(robot), trace=trace)
    assert robot.motion().status is MotionStatus.IDLE
    events = [json.loads(line) for line in trace.read_text().splitlines()]
    assert any(e["event"] == "halted" and "interrupted" in e["reason"] for e in events)
    assert events[-1]["event"] == "summary" and events[-1]["status"] == "FAILURE"


def test_subtree_arguments_are_scoped(monkeypatch):
    def evaluate(expr, env):  # stands in for skilldsl.lang.evaluate: a Name reads a parameter
        assert isinstance(expr, ast.Name)
        return env.param(expr.name)

    monkeypatch.setattr("skilldsl.compiler.tree.evaluate", evaluate)
    body = ast.Sequence((ast.SetBlackboard("out", ast.Name("x")),))
    sub = ast.Subtree("store", params=(ast.Param("x", "number"),), body=body)
    tree = ast.Sequence((ast.SubtreeCall("store", (ast.Option("x", ast.Name("p")),)),
                         ast.SubtreeCall("store", (ast.Option("x", num(7)),))))
    task = ast.Task("t", params=(ast.Param("p", "number", num(2)),), subtrees=(sub,), tree=tree)
    compiled = compile_task(task, params={"p": 5}, actions={}, predicates={})
    first, second = compiled.root.children
    assert first.name == second.name == "store"  # each instance is named after the subtree
    first_set, second_set = first.children[0], second.children[0]
    env = compiled.context(KinematicRobot()).environment()
    assert first_set.value(env) == 5 and second_set.value(env) == 7  # the call's argument, not the task's
    result = run(compiled.tree, compiled.context(KinematicRobot()))
    assert result.status == "SUCCESS" and py_trees.blackboard.Blackboard.get("/out") == 7


def test_an_error_in_a_behaviour_stops_the_robot_and_propagates():
    robot = KinematicRobot({"start": {"position": [0.6, 0.3, 0.2], "rpy_deg": [180, 0, 0]}})

    class Broken(nodes.Leaf):
        def update(self):
            if self.robot.time > 0.2:
                raise RuntimeError("sensor unplugged")
            return R

    tree = ast.Parallel((ast.MoveHome(duration=num(2.0)), act("broken")), policy="all")
    compiled = compile_tree(tree, {"broken": lambda: Broken("broken")})
    with pytest.raises(RuntimeError, match="sensor unplugged"):
        run(compiled.tree, compiled.context(robot))
    assert robot.motion().status is MotionStatus.IDLE


def test_subtree_scoping_is_lexical_and_counts_can_use_subtree_parameters(monkeypatch):
    def evaluate(expr, env):  # stands in for skilldsl.lang.evaluate: a Name reads a parameter
        return env.param(expr.name)

    monkeypatch.setattr("skilldsl.compiler.tree.evaluate", evaluate)
    inner = ast.Subtree("inner", body=ast.SetBlackboard("seen", ast.Name("m")))  # m: the task's parameter
    outer = ast.Subtree("outer", params=(ast.Param("m", "number"), ast.Param("tries", "number")),
                        body=ast.Retry(ast.Sequence((ast.SetBlackboard("own", ast.Name("m")),
                                                     ast.SubtreeCall("inner"))), times=ast.Name("tries")))
    tree = ast.SubtreeCall("outer", (ast.Option("m", num(1)), ast.Option("tries", ast.Name("n"))))
    task = ast.Task("t", params=(ast.Param("m", "number", num(9)), ast.Param("n", "number", num(4))),
                    subtrees=(inner, outer), tree=tree)
    compiled = compile_task(task, actions={}, predicates={})
    assert isinstance(compiled.root, py_trees.decorators.Retry) and compiled.root.num_failures == 4
    assert run(compiled.tree, compiled.context(KinematicRobot())).status == "SUCCESS"
    storage = py_trees.blackboard.Blackboard.storage
    assert (storage["/own"], storage["/seen"]) == (1, 9)
