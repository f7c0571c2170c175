"""Breakpoints, stepping and forced results (skilldsl.runtime.control), driven without a browser: from the
controller's ``on_stop`` callback in the loop's thread, and from another thread as the live page's server does."""

import json
import threading

import pytest

import skilldsl
from skilldsl import api
from skilldsl.errors import UserError
from skilldsl.robot.kinematic import KinematicRobot
from skilldsl.runtime.control import Breakpoint, Force, RunController, parse_breakpoint, parse_force

TASK = """\
task control_fixture
tree {
    sequence memory "main" {
        set bb.phase = 1
        fallback memory "try" {
            wait(0.4 s)
            set bb.phase = 2
        }
        @break wait(0.2 s)
        set bb.phase = 3
    }
}
"""
WAIT = "main/try/wait 0.4 s"


@pytest.fixture
def task(tmp_path):
    path = tmp_path / "control.task"
    path.write_text(TASK)
    return api.compile(skilldsl.load_task(path))


def run(task, controller, tmp_path, name="run"):
    trace = tmp_path / f"{name}.jsonl"
    robot = KinematicRobot()
    result = skilldsl.run_task(task, robot=robot, trace=trace, controller=controller)
    events = [json.loads(line) for line in trace.read_text().splitlines()]
    return result, events, robot


def body(events):
    """The events without the start event's tree and the wall-clock free parts compared across runs."""
    return [e for e in events if e["event"] != "start"]


def test_a_controller_that_nobody_uses_changes_nothing(task, tmp_path):
    plain, plain_events, _ = run(task, None, tmp_path, "plain")
    watched, watched_events, _ = run(task, RunController(), tmp_path, "watched")
    assert plain.status == watched.status == "SUCCESS"
    assert body(plain_events) == body(watched_events)
    assert not {"paused", "resumed", "forced"} & {e["event"] for e in watched_events}


def test_a_breakpoint_before_a_node_stops_the_clock_until_resumed(task, tmp_path):
    seen = []

    def on_stop(controller, stop):
        seen.append((stop, robot_time()))
        controller.resume()

    controller = RunController([Breakpoint(WAIT)], on_stop=on_stop)
    robot = KinematicRobot()
    robot_time = lambda: robot.time  # noqa: E731
    trace = tmp_path / "t.jsonl"
    result = skilldsl.run_task(task, robot=robot, trace=trace, controller=controller)
    assert result.succeeded
    (stop, at), = seen
    assert (stop.node, stop.when, stop.reason, stop.tick) == (WAIT, "before", "breakpoint", 0)
    assert at == stop.t == 0.0
    events = [json.loads(line) for line in trace.read_text().splitlines()]
    paused = next(i for i, e in enumerate(events) if e["event"] == "paused")
    started = next(i for i, e in enumerate(events) if e.get("node") == WAIT and e.get("to") == "RUNNING")
    assert paused < started   # stopped before the wait started
    assert events[paused + 1]["event"] == "resumed"


def test_after_breakpoint_and_finish_stop_where_the_node_ends(task, tmp_path):
    stops = []

    def on_stop(controller, stop):
        stops.append(stop)
        controller.finish() if stop.when == "before" else controller.resume()

    controller = RunController([Breakpoint(WAIT)], on_stop=on_stop)
    result, events, _ = run(task, controller, tmp_path)
    assert result.succeeded
    before, end = stops
    assert (end.node, end.when) == (WAIT, "after") and end.reason.endswith("(SUCCESS)")
    assert end.t == pytest.approx(0.4, abs=0.021)   # the wait's own 0.4 s, at 50 Hz ticks


def test_stepping_runs_one_tick_at_a_time(task, tmp_path):
    stops = []

    def on_stop(controller, stop):
        stops.append(stop)
        controller.step() if len(stops) < 4 else controller.resume()

    controller = RunController(on_stop=on_stop)
    controller.pause()
    result, _, _ = run(task, controller, tmp_path)
    assert result.succeeded
    assert [s.tick for s in stops] == [0, 1, 2, 3]
    assert [s.t for s in stops] == pytest.approx([0.0, 0.02, 0.04, 0.06])
    assert all(s.node is None and s.when == "tick" for s in stops)


def test_forcing_failure_makes_the_fallback_run_its_next_child(task, tmp_path):
    controller = RunController(forces=[Force(WAIT, "FAILURE")])
    result, events, _ = run(task, controller, tmp_path)
    assert result.succeeded
    forced = [e for e in events if e["event"] == "forced"]
    assert [(e["node"], e["status"], e["t"]) for e in forced] == [(WAIT, "FAILURE", 0.0)]
    ended = next(e for e in events if e.get("node") == WAIT and e["event"] == "status")
    assert (ended["to"], ended["message"]) == ("FAILURE", "forced FAILURE")
    writes = [e["value"] for e in events if e["event"] == "blackboard" and e["key"] == "/phase"]
    assert writes == [1, 2, 3]   # the fallback's next child ran
    assert result.duration == pytest.approx(0.2, abs=0.021)  # the 0.4 s wait never ran


def test_a_forced_running_node_is_halted_first_and_once_means_once(tmp_path):
    path = tmp_path / "loop.task"
    path.write_text("task loop\ntree {\n    repeat(2) {\n        fallback memory {\n            wait(1 s)\n"
                    "            set bb.fell = true\n        }\n    }\n}\n")
    task = api.compile(skilldsl.load_task(path))
    wait = "repeat 2/fallback/wait 1 s"
    stops = []

    def on_stop(controller, stop):
        stops.append(stop)
        if len(stops) == 1:
            controller.step()   # stops again before tick 1, with the wait running
        else:
            controller.force(wait, "FAILURE", once=True)
            controller.resume()

    controller = RunController(on_stop=on_stop)
    controller.pause()
    result, events, _ = run(task, controller, tmp_path)
    assert result.succeeded
    forced = [e for e in events if e["event"] == "forced"]
    assert len(forced) == 1 and forced[0]["tick"] == 1 and forced[0]["once"] is True
    # the first round's wait was cut at 0.02 s, the second ran its whole second
    assert result.duration == pytest.approx(1.02, abs=0.021)
    outcomes = [(o.node, o.status) for o in result.outcomes if o.node == wait]
    assert outcomes == [(wait, "FAILURE"), (wait, "SUCCESS")]


def test_halt_from_another_thread_ends_the_run_with_failure(task, tmp_path):
    controller = RunController([Breakpoint("main/wait 0.2 s", "before")])
    stopped = threading.Event()
    controller.listeners.append(lambda state: state["stopped"] and stopped.set())
    outcome = {}
    thread = threading.Thread(target=lambda: outcome.update(result=run(task, controller, tmp_path)))
    thread.start()
    assert stopped.wait(10)
    controller.halt()
    thread.join(10)
    result, events, robot = outcome["result"]
    assert result.status == "FAILURE" and result.reason == "halted at 'main/wait 0.2 s'"
    assert events[-1]["event"] == "summary"


def test_marked_breakpoints_count_only_when_asked(task, tmp_path):
    stops = []
    marked = RunController(marked=True, on_stop=lambda c, s: (stops.append(s.node), c.resume()))
    run(task, marked, tmp_path, "marked")
    assert stops == ["main/wait 0.2 s"]
    stops.clear()
    run(task, RunController(on_stop=lambda c, s: (stops.append(s.node), c.resume())), tmp_path, "unmarked")
    assert stops == []


def test_unknown_paths_are_refused_before_the_run_with_a_hint(task, tmp_path):
    with pytest.raises(UserError, match=r"no node 'main/try/wiat 0.4 s' .*did you mean 'main/try/wait 0.4 s'"):
        run(task, RunController([Breakpoint("main/try/wiat 0.4 s")]), tmp_path)
    with pytest.raises(UserError, match=r"did you mean 'main/try/wait 0.4 s'"):
        run(task, RunController(forces=[Force("wait 0.4 s", "SUCCESS")]), tmp_path)


@pytest.mark.parametrize(("text", "expected"), [
    ("main/pick", Breakpoint("main/pick")), ("main/pick:after", Breakpoint("main/pick", "after")),
    ("main/a:b", Breakpoint("main/a:b"))])
def test_breakpoint_texts(text, expected):
    assert parse_breakpoint(text) == expected


@pytest.mark.parametrize(("text", "expected"), [
    ("main/pick=FAILURE", Force("main/pick", "FAILURE")),
    ("main/pick=success:once", Force("main/pick", "SUCCESS", True)),
    ("a=b/c=FAILURE", Force("a=b/c", "FAILURE"))])
def test_force_texts(text, expected):
    assert parse_force(text) == expected


@pytest.mark.parametrize("text", ["main/pick", "main/pick=RUNNING", "=FAILURE", "main/pick=FAILURE:twice"])
def test_malformed_force_texts(text):
    with pytest.raises(ValueError, match="NODE_PATH=FAILURE"):
        parse_force(text)
