"""SIGTERM (docker stop, systemd, CI timeouts) and Ctrl-C during ``skilldsl run``: the tree is halted (the
robot stops), the trace is complete and valid JSON, the exit code is 143 or 130. On both robots."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from hostile_helpers import LONG_WAIT_TASK


def _interrupt_run(folder, robot: str, signum: int) -> subprocess.CompletedProcess:
    """Start ``skilldsl run`` of a long wait, send ``signum`` once the trace is being written, wait for it."""
    (folder / "long.task").write_text(LONG_WAIT_TASK)
    command = [sys.executable, "-m", "skilldsl.cli", "run", "long.task", "--robot", robot,
               "--trace", "t.jsonl", "--max-time", "100000"]
    process = subprocess.Popen(command, cwd=folder, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while not _started(folder) and process.poll() is None and time.monotonic() < deadline:
        time.sleep(0.1)
    time.sleep(0.5)
    process.send_signal(signum)
    out, err = process.communicate(timeout=60)
    return subprocess.CompletedProcess(command, process.returncode, out, err)


@pytest.mark.parametrize("robot", ["kinematic", "pybullet"])
@pytest.mark.parametrize("signum, code, name", [(signal.SIGTERM, 143, "SIGTERM"), (signal.SIGINT, 130, "Ctrl-C")],
                         ids=["SIGTERM", "SIGINT"])
def test_interrupted_run_halts_and_completes_its_trace(tmp_path, robot, signum, code, name, ctrl_c_delivered):
    result = _interrupt_run(tmp_path, robot, signum)
    assert result.returncode == code, result.stderr
    assert "Traceback" not in result.stderr
    assert "robot stopped" in result.stderr
    events = [json.loads(line) for line in (tmp_path / "t.jsonl").read_text().splitlines()]
    assert events[0]["event"] == "start"
    assert any(e["event"] == "halted" and e["node"].endswith("wait 100000 s") for e in events)
    summary = events[-1]
    assert summary["event"] == "summary" and summary["status"] == "FAILURE"
    assert summary["reason"] == f"interrupted ({name})"
    assert summary["outcomes"][-1]["status"] == "HALTED"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["long.task", "t.jsonl"]  # no temporary left


TASKS = Path(__file__).resolve().parents[2] / "tasks"


# the peg starting above an estimate 6 mm off the ring: a search of many attempts (~120 s of robot time) that is
# still under way when the signal comes, however fast the machine (from the ring's centre the whole run took ~1 s
# after its first skill, and a fast machine had finished, its handler gone, when the signal came)
@pytest.mark.parametrize("task, estimate", [("wipe_table.task", None), ("peg_ring.task", (0.407, 0.005))])
def test_sigterm_halts_an_experiment_in_its_scene(tmp_path, task, estimate):
    options = []
    if estimate is not None:        # the scene's start above the estimate, as the campaign's trials have it
        from skilldsl.assembly.scene import peg_ring_scene
        from skilldsl.scenes.file import scene_yaml

        scene = tmp_path.parent / f"{tmp_path.name}-scene.yaml"
        scene.write_text(scene_yaml(peg_ring_scene(estimate)))
        options = ["--scene", str(scene), "--param", f"estimate=({estimate[0]}, {estimate[1]}, 0)"]
    command = [sys.executable, "-m", "skilldsl.cli", "run", str(TASKS / task), *options, "--trace", "t.jsonl"]
    process = subprocess.Popen(command, cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    first_skill = ""
    while process.poll() is None and " SUCCESS " not in first_skill:
        first_skill = process.stdout.readline()   # the first skill's line: the run is under way
    time.sleep(0.5)                               # into the next motion
    process.send_signal(signal.SIGTERM)
    out, err = process.communicate(timeout=60)
    assert process.returncode == 143, err
    assert "Traceback" not in err and "robot stopped" in err
    events = [json.loads(line) for line in (tmp_path / "t.jsonl").read_text().splitlines()]
    assert events[0]["event"] == "start"
    halted = [e for e in events if e["event"] == "halted"]
    assert halted and all(e["node"] for e in halted)
    summary = summary_of(events)
    assert summary["duration"] > 0            # halted mid-run, not before the first tick
    assert summary["status"] == "FAILURE" and summary["reason"] == "interrupted (SIGTERM)"
    assert [p.name for p in tmp_path.iterdir()] == ["t.jsonl"]  # no temporary left


def _started(folder) -> bool:
    """Whether the run has written its start event (then it sets the tree up) to its trace, which is written in
    place as the run goes."""
    trace = folder / "t.jsonl"
    return trace.is_file() and trace.stat().st_size > 0


def summary_of(events: list[dict]) -> dict:
    assert events[-1]["event"] == "summary"
    return events[-1]


def test_sigterm_while_the_tree_is_set_up_still_completes_the_trace(tmp_path):
    """Loading a task's models takes seconds before the first tick: a SIGTERM then ends the trace too."""
    command = [sys.executable, "-m", "skilldsl.cli", "run", str(TASKS / "wipe_table.task"), "--trace", "t.jsonl"]
    process = subprocess.Popen(command, cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while not _started(tmp_path) and process.poll() is None and time.monotonic() < deadline:
        time.sleep(0.02)
    process.send_signal(signal.SIGTERM)
    _, err = process.communicate(timeout=60)
    assert process.returncode == 143 and "Traceback" not in err
    events = [json.loads(line) for line in (tmp_path / "t.jsonl").read_text().splitlines()]
    assert events[0]["event"] == "start" and summary_of(events)["reason"] == "interrupted (SIGTERM)"


def test_a_run_stopped_before_its_first_event_leaves_no_trace_not_an_empty_one(tmp_path):
    from skilldsl.errors import Terminated
    from skilldsl.runtime.trace import TraceSink

    with pytest.raises(Terminated), TraceSink(tmp_path / "t.jsonl"):
        raise Terminated()
    assert list(tmp_path.iterdir()) == []
