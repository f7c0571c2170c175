"""The trace is written where it is asked for, a flushed JSON line at a time: a killed run leaves every event up
to the kill, which view and show --status read (skipping a cut last line with a warning); the previous trace at
that path is kept as T.previous, and never where that would overwrite an input."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from hostile_helpers import cli, example_copy

from skilldsl.runtime.trace import TraceSink

ROOT = Path(__file__).resolve().parents[2]
RUN = ("run", "sequence.task", "--robot", "kinematic", "--scene", "scene.yaml")


def events(path: Path) -> list[dict]:
    return [json.loads(line) for line in path.read_text().splitlines()]


def test_a_run_killed_in_the_middle_leaves_a_trace_that_view_and_show_status_read(tmp_path, capsys, monkeypatch):
    trace = tmp_path / "T.jsonl"
    command = [sys.executable, "-m", "skilldsl.cli", "run", str(ROOT / "tasks" / "pour_drink.task"),
               "--trace", str(trace)]
    process = subprocess.Popen(command, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    deadline = time.monotonic() + 180
    while process.poll() is None and time.monotonic() < deadline and not (
            trace.is_file() and b'"node": "POUR_DRINK/pick", "from": "INVALID", "to": "RUNNING"' in trace.read_bytes()):
        time.sleep(0.02)   # the trace grows while the run goes (`tail -f` follows it): wait for the first skill
    assert process.poll() is None, process.stderr.read().decode()
    process.send_signal(signal.SIGKILL)   # pick takes 14 s of robot time, seconds of wall time: it is under way
    process.wait(timeout=60)
    kept = events(trace)   # every line is whole: the run flushes after every tick
    assert kept[0]["event"] == "start" and kept[-1]["event"] != "summary"
    assert {"node": "POUR_DRINK/pick", "to": "RUNNING"}.items() <= kept[1].items()

    monkeypatch.chdir(ROOT)
    view = cli(capsys, "view", trace, "-o", tmp_path / "page.html")
    assert view.code == 0 and "did not finish" in (tmp_path / "page.html").read_text()
    status = cli(capsys, "show", "tasks/pour_drink.task", "--status", trace)
    assert status.code == 0 and "pick" in status.out and "RUNNING" in status.out

    with trace.open("ab") as cut:   # a kill in the middle of writing a line leaves it cut
        cut.write(b'{"event": "status", "t": 1.2, "node": "POUR_DR')
    view = cli(capsys, "view", trace, "-o", tmp_path / "page.html")
    assert view.code == 0 and f"{trace}:{len(kept) + 1}: the last line is cut" in view.err
    status = cli(capsys, "show", "tasks/pour_drink.task", "--status", trace)
    assert status.code == 0 and "the last line is cut" in status.err


def test_a_cut_line_before_the_last_is_still_an_error(tmp_path, capsys):
    trace = tmp_path / "t.jsonl"
    trace.write_text('{"event": "start", "t": 0.0}\n{"event": "sta\n{"event": "summary"}\n')
    outcome = cli(capsys, "view", trace)
    assert outcome.code == 2 and f"{trace}:2:" in outcome.err and "not a JSON trace event" in outcome.err


def test_each_flush_is_in_the_file_while_the_run_goes(tmp_path):
    path = tmp_path / "t.jsonl"
    with TraceSink(path) as sink:
        sink({"event": "start", "t": 0.0})
        sink.flush()
        assert events(path) == [{"event": "start", "t": 0.0}]
        sink({"event": "status", "t": 0.02})
        sink.flush()
        assert [e["event"] for e in events(path)] == ["start", "status"]


def test_the_previous_trace_is_kept_as_previous_once_the_new_run_writes(tmp_path, capsys, monkeypatch):
    folder = example_copy(tmp_path)
    monkeypatch.chdir(folder)
    assert cli(capsys, *RUN, "--trace", "T", "--seed", "1").code == 0
    first = (folder / "T").read_bytes()
    # a run refused before it starts leaves T alone
    assert cli(capsys, *RUN, "--trace", "T", "--param", "nothing=1").code == 2
    assert (folder / "T").read_bytes() == first and not (folder / "T.previous").exists()
    assert cli(capsys, *RUN, "--trace", "T", "--seed", "2").code == 0
    assert (folder / "T.previous").read_bytes() == first
    assert events(folder / "T")[-1]["event"] == "summary" and (folder / "T").read_bytes() != first


def test_a_trace_whose_previous_would_overwrite_an_input_is_refused(tmp_path, capsys, monkeypatch):
    folder = example_copy(tmp_path)
    monkeypatch.chdir(folder)
    (folder / "scene.yaml").rename(folder / "S.previous")
    (folder / "S").write_text("an earlier trace")
    outcome = cli(capsys, "run", "sequence.task", "--robot", "kinematic", "--scene", "S.previous", "--trace", "S")
    assert outcome.code == 2 and "would be kept as S.previous, which is one of the inputs" in outcome.err
    assert (folder / "S").read_text() == "an earlier trace" and "markers" in (folder / "S.previous").read_text()


@pytest.mark.parametrize("named", ["link", "devnull"])
def test_a_trace_link_is_moved_aside_never_written_through(tmp_path, named):
    target = tmp_path / "elsewhere.jsonl"
    target.write_text("not to be written\n")
    path = tmp_path / "t.jsonl"
    path.symlink_to(target if named == "link" else "/dev/null")
    with TraceSink(path) as sink:
        sink({"event": "start"})
    assert target.read_text() == "not to be written\n"
    if named == "link":
        assert not path.is_symlink() and events(path) == [{"event": "start"}]
        assert (tmp_path / "t.jsonl.previous").resolve() == target
