"""Statuses of composites and decorators against Table I of the skill-transfer paper (and py_trees).

Trees are built from the same classes the compiler emits, with scripted leaves, and run by the runtime on
the kinematic robot's clock (50 Hz ticks).
"""

import py_trees
import pytest
from runtime_scripted import INVALID, F, Outcomes, R, S, Scripted

from skilldsl.nodes import RobotClockTimeout, SuccessOnThreshold, ThresholdParallel
from skilldsl.robot.kinematic import KinematicRobot
from skilldsl.runtime.loop import run

composites, decorators = py_trees.composites, py_trees.decorators


def run_tree(root, max_time=2.0):
    return run(root, KinematicRobot(), tick_hz=50, max_time=max_time)


def seq(*children, memory=True):
    return composites.Sequence("seq", memory=memory, children=list(children))


def sel(*children, memory=True):
    return composites.Selector("sel", memory=memory, children=list(children))


# --- Sequence: S if all S, F if one F, R if one R -----------------------------------------------------------
def test_sequence_succeeds_when_all_children_succeed():
    a, b = Scripted("a", S), Scripted("b", S)
    result = run_tree(seq(a, b))
    assert result.status == "SUCCESS" and result.ticks == 1


def test_sequence_fails_at_the_first_failure_and_skips_the_rest():
    a, b, c = Scripted("a", S), Scripted("b", F), Scripted("c", S)
    result = run_tree(seq(a, b, c))
    assert result.status == "FAILURE" and c.runs == 0


def test_sequence_is_running_while_a_child_runs_and_memory_resumes_there():
    a, b = Scripted("a", S), Scripted("b", R, R, S)
    result = run_tree(seq(a, b))
    assert result.status == "SUCCESS" and result.ticks == 3
    assert a.ticks == 1 and b.runs == 1


def test_reactive_sequence_rechecks_earlier_children_and_halts_the_running_one():
    guard, action = Scripted("guard", S, S, F, kind="condition"), Scripted("action", R)
    result = run_tree(seq(guard, action, memory=False))
    assert result.status == "FAILURE" and result.ticks == 3
    assert guard.ticks == 3 and action.halts == 1


# --- Selector (fallback): S if one S, F if all F, R if one R ------------------------------------------------
def test_selector_succeeds_on_the_first_success():
    a, b, c = Scripted("a", F), Scripted("b", S), Scripted("c", S)
    assert run_tree(sel(a, b, c)).status == "SUCCESS" and c.runs == 0


def test_selector_fails_when_all_children_fail():
    assert run_tree(sel(Scripted("a", F), Scripted("b", F))).status == "FAILURE"


def test_selector_runs_with_its_running_child():
    a, b = Scripted("a", F), Scripted("b", R, R, S)
    result = run_tree(sel(a, b))
    assert result.status == "SUCCESS" and result.ticks == 3 and a.runs == 1


def test_reactive_selector_preempts_a_running_lower_priority_child():
    high, low = Scripted("high", F, F, S, kind="condition"), Scripted("low", R)
    result = run_tree(sel(high, low, memory=False))
    assert result.status == "SUCCESS" and result.ticks == 3 and low.halts == 1


# --- Parallel: S if all S, F if one F, else R ------------------------------------------------------------------
def test_parallel_all_succeeds_when_every_child_succeeded():
    a, b = Scripted("a", S), Scripted("b", R, R, S)
    result = run_tree(composites.Parallel("par", py_trees.common.ParallelPolicy.SuccessOnAll(), [a, b]))
    assert result.status == "SUCCESS" and result.ticks == 3 and a.runs == 1


def test_parallel_all_fails_on_one_failure_and_halts_the_others():
    a, b = Scripted("a", R, F), Scripted("b", R)
    result = run_tree(composites.Parallel("par", py_trees.common.ParallelPolicy.SuccessOnAll(), [a, b]))
    assert result.status == "FAILURE" and result.ticks == 2 and b.halts == 1


def test_parallel_one_succeeds_on_a_success_and_fails_only_when_all_failed():
    a, b = Scripted("a", F), Scripted("b", R, S)
    result = run_tree(ThresholdParallel("par", SuccessOnThreshold(1, 2), [a, b]))
    assert result.status == "SUCCESS" and result.ticks == 2
    assert run_tree(ThresholdParallel("par", SuccessOnThreshold(1, 2), [Scripted("a", F), Scripted("b", R, F)])
                    ).status == "FAILURE"


def test_a_condition_in_a_running_parallel_is_re_evaluated_every_tick_and_halts_the_action():
    # Table I: a condition never returns RUNNING; beside a running skill it watches at every tick
    skill = Scripted("insert", R)
    watch = Scripted("no contact", S, S, F, kind="condition")
    result = run_tree(ThresholdParallel("par", SuccessOnThreshold(2, 1), [skill, watch]))
    assert result.status == "FAILURE" and result.ticks == 3
    assert watch.ticks == 3 and skill.runs == 1 and skill.halts == 1


def test_a_finished_action_in_a_running_parallel_is_not_restarted():
    done, busy = Scripted("done", S), Scripted("busy", R, R, S)
    result = run_tree(ThresholdParallel("par", SuccessOnThreshold(2, 1), [done, busy]))
    assert result.status == "SUCCESS" and done.runs == 1 and done.ticks == 1


@pytest.mark.parametrize("scripts, expected, ticks", [
    ((("a", S), ("b", R, S), ("c", R)), "SUCCESS", 2),     # 2 of 3 succeeded; c is halted
    ((("a", F), ("b", R, F), ("c", R)), "FAILURE", 2),     # 2 failed: 2 successes out of reach
    ((("a", F), ("b", R, S), ("c", R, R, S)), "SUCCESS", 3),
])
def test_parallel_thresholds(scripts, expected, ticks):
    children = [Scripted(name, *script) for name, *script in scripts]
    result = run_tree(ThresholdParallel("par", SuccessOnThreshold(success=2), children))
    assert (result.status, result.ticks) == (expected, ticks)
    assert all(child.status != R for child in children)


# --- decorators ---------------------------------------------------------------------------------------------
def test_retry_reruns_after_failures_up_to_n_attempts():
    child = Outcomes("child", F, F, S)
    assert run_tree(decorators.Retry("retry", child, num_failures=3)).status == "SUCCESS" and child.runs == 3
    child = Outcomes("child", F)
    assert run_tree(decorators.Retry("retry", child, num_failures=3)).status == "FAILURE" and child.runs == 3


def test_repeat_runs_n_successes_and_stops_at_a_failure():
    child = Outcomes("child", S)
    assert run_tree(decorators.Repeat("repeat", child, num_success=4)).status == "SUCCESS" and child.runs == 4
    child = Outcomes("child", S, F)
    assert run_tree(decorators.Repeat("repeat", child, num_success=4)).status == "FAILURE" and child.runs == 2


@pytest.mark.parametrize("decorator, child_status, expected", [
    (decorators.Inverter, S, "FAILURE"), (decorators.Inverter, F, "SUCCESS"),
    (decorators.FailureIsSuccess, F, "SUCCESS"), (decorators.FailureIsSuccess, S, "SUCCESS"),
    (decorators.SuccessIsFailure, S, "FAILURE"), (decorators.SuccessIsFailure, F, "FAILURE"),
])
def test_status_mapping_decorators(decorator, child_status, expected):
    child = Scripted("child", R, child_status)
    result = run_tree(decorator(name="d", child=child))
    assert result.status == expected and result.ticks == 2  # RUNNING passes through


def test_timeout_on_the_robot_clock_halts_the_child():
    child = Scripted("child", R)
    result = run_tree(RobotClockTimeout("timeout", child, duration=0.1))
    assert result.status == "FAILURE" and child.halts == 1
    assert result.duration == pytest.approx(0.1)  # 5 ticks of 20 ms, whatever the wall time
    halted = [o for o in result.outcomes if o.status == "HALTED"]
    assert halted and "timed out after 0.1 s" in halted[0].message


def test_timeout_passes_a_child_that_ends_in_time():
    child = Scripted("child", R, R, S)
    assert run_tree(RobotClockTimeout("timeout", child, duration=1.0)).status == "SUCCESS"
    assert child.halts == 0


def test_time_limit_halts_the_tree():
    child = Scripted("forever", R)
    result = run_tree(seq(child), max_time=0.5)
    assert result.status == "FAILURE" and "time limit" in result.reason
    assert child.halts == 1 and child.status == INVALID


def test_trace_names_the_reason_of_each_halt(tmp_path):
    import json

    high, low = Scripted("high", F, R, kind="condition"), Scripted("low", R)
    trace = tmp_path / "t.jsonl"
    result = run(sel(high, low, memory=False), KinematicRobot(), max_time=0.1, trace=trace)
    events = [json.loads(line) for line in trace.read_text().splitlines()]
    halts = [(e["node"], e["reason"]) for e in events if e["event"] == "halted"]
    assert halts[0] == ("sel/low", "preempted by 'high' (RUNNING) in 'sel'")
    assert halts[1] == ("sel/high", "time limit of 0.1 s reached") and result.status == "FAILURE"


def test_a_failure_reports_the_failing_leaf():
    class Failing(Scripted):
        def update(self):
            self.feedback_message = "gripper jammed"
            return F

    result = run_tree(seq(Scripted("a", S), sel(Scripted("b", F), Failing("c", F))))
    assert result.reason == "'c' failed: gripper jammed"
