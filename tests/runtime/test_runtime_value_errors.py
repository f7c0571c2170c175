"""Values only known at run time: parameter defaults that need perception, and values of the wrong type,
which fail their node with a located message instead of ending the run (issue 12)."""

from __future__ import annotations

from skilldsl import api
from skilldsl.cli.show import render
from skilldsl.robot.kinematic import KinematicRobot

SCENE = {"markers": {1: {"position": [0.4, 0.1, 0.05], "rpy_deg": [0, 0, 0]}}}


def load(tmp_path, text):
    path = tmp_path / "t.task"
    path.write_text(text)
    return api.load_task(path), str(path)


def test_a_pose_default_from_perception_is_evaluated_where_it_is_used(tmp_path):
    task, _ = load(tmp_path, "task t\nmarker cup = 1\n"
                   "param above_cup: pose = pose(cup).offset_world(0, 0, 10 cm)\n"
                   "tree { condition distance(above_cup, pose(cup)) < 0.1001 and above_cup.z > 0.149 }\n")
    compiled = api.compile(task)
    assert "above_cup" in render(compiled.root, "ascii")
    result = api.run_task(compiled, robot=KinematicRobot(SCENE))
    assert result.status == "SUCCESS"


def test_a_comparison_of_a_vector_fails_the_condition_with_its_location(tmp_path):
    task, path = load(tmp_path, "task t\ntree { sequence memory {\n  set bb.v = (1, 2, 3)\n  fallback memory {\n"
                      "    condition bb.v > 2\n    condition bb.v.x + bb.v > 2\n    condition true\n  }\n} }\n")
    result = api.run_task(api.compile(task), robot=KinematicRobot())
    assert result.status == "SUCCESS"
    messages = {event["node"].rsplit("/", 1)[-1]: event.get("message") for event in _statuses(task, tmp_path)}
    assert messages["bb.v > 2"] == f"{path}:5:5: '>' compares numbers, but bb.v is the vector (1, 2, 3)"
    assert messages["bb.v.x + bb.v > 2"].startswith(f"{path}:6:15: expected a number")


def test_a_division_by_zero_at_run_time_fails_the_set(tmp_path):
    task, path = load(tmp_path, "task t\ntree { sequence memory {\n  set bb.z = 0\n  set bb.q = 1 / bb.z\n} }\n")
    result = api.run_task(api.compile(task), robot=KinematicRobot())
    assert result.status == "FAILURE"
    assert result.outcomes[-1].message == f"{path}:4:14: division by zero"


def _statuses(task, tmp_path):
    import json

    trace = tmp_path / "trace.jsonl"
    api.run_task(api.compile(task), robot=KinematicRobot(), trace=trace)
    events = [json.loads(line) for line in trace.read_text().splitlines()]
    return [e for e in events if e["event"] == "status" and e["to"] == "FAILURE"]
