"""SIGTERM (docker stop, systemd, CI timeouts) and Ctrl-C during ``skilldsl run``: the tree is halted (the
robot stops), the trace is complete and valid JSON, the exit code is 143 or 130. On both robots."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time

import pytest
from hostile_helpers import LONG_WAIT_TASK


def _interrupt_run(folder, robot: str, signum: int) -> subprocess.CompletedProcess:
    """Start ``skilldsl run`` of a long wait, send ``signum`` once the trace is being written, wait for it."""
    (folder / "long.task").write_text(LONG_WAIT_TASK)
    command = [sys.executable, "-m", "skilldsl.cli", "run", "long.task", "--robot", robot,
               "--trace", "t.jsonl", "--max-time", "100000"]
    process = subprocess.Popen(command, cwd=folder, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while not list(folder.glob(".t.jsonl.*")) and process.poll() is None and time.monotonic() < deadline:
        time.sleep(0.1)  # the run has started once its temporary trace exists
    time.sleep(0.5)
    process.send_signal(signum)
    out, err = process.communicate(timeout=60)
    return subprocess.CompletedProcess(command, process.returncode, out, err)


@pytest.mark.parametrize("robot", ["kinematic", "pybullet"])
@pytest.mark.parametrize("signum, code, name", [(signal.SIGTERM, 143, "SIGTERM"), (signal.SIGINT, 130, "Ctrl-C")],
                         ids=["SIGTERM", "SIGINT"])
def test_interrupted_run_halts_and_completes_its_trace(tmp_path, robot, signum, code, name):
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
