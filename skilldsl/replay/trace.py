"""Reading a run's JSON-lines trace (see :mod:`skilldsl.runtime.loop`) and the tree's state at the end of it."""

from __future__ import annotations

import json
import logging
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from skilldsl.files.inputs import problem, read_regular_file
from skilldsl.files.limits import MAX_TRACE_BYTES
from skilldsl.replay.recording import RecordingError

log = logging.getLogger(__name__)


@dataclass
class Trace:
    """The events of one run, in order; ``start`` and ``summary`` are its first and last (``summary`` is
    empty for a run that did not end, e.g. a killed process)."""

    path: Path
    events: list[dict[str, Any]] = field(default_factory=list)

    @property
    def start(self) -> dict[str, Any]:
        return self.events[0] if self.events and self.events[0].get("event") == "start" else {}

    @property
    def summary(self) -> dict[str, Any]:
        return self.events[-1] if self.events and self.events[-1].get("event") == "summary" else {}

    def outline(self) -> list[dict[str, Any]]:
        """Every node (``{"node": path, "depth": n, "type": ...}``) depth-first: the start event's tree, or
        for traces without one the paths the events name, each after its ancestors."""
        if self.start.get("tree"):
            return list(self.start["tree"])
        seen: dict[str, dict[str, str]] = {}
        for event in self.events:
            path = event.get("node")
            if path is None:
                continue
            parts = path.split("/")
            for depth in range(1, len(parts) + 1):
                seen.setdefault("/".join(parts[:depth]), {"node": "/".join(parts[:depth]), "depth": depth - 1})
        return sorted(seen.values(), key=lambda n: n["node"].split("/"))

    def final_state(self) -> dict[str, tuple[str, str]]:
        """Path -> (status, message) after the last event: the status of its last change (INVALID for a
        node never ticked) and its latest feedback message."""
        state = {node["node"]: ("INVALID", "") for node in self.outline()}
        for event in self.events:
            if event.get("event") == "status":
                state[event["node"]] = (event["to"], event.get("message", ""))
            elif event.get("event") == "feedback":
                state[event["node"]] = (state.get(event["node"], ("INVALID", ""))[0], event.get("message", ""))
        return state


def read_trace(path: str | Path) -> Trace:
    """The trace at ``path``; a file that is not a trace raises :class:`RecordingError` at the bad line.

    A trace whose run was killed ends anywhere: its last line may be cut (no newline, not JSON); that line is
    skipped with a warning, and the events before it are the run up to the kill. Any other bad line is an
    error: the file is not a trace, or it was damaged."""
    path = Path(path)
    try:
        data = read_regular_file(path, MAX_TRACE_BYTES)
    except OSError as error:
        raise RecordingError(problem(error, "trace"), str(path)) from None
    lines = data.split(b"\n")
    cut = lines.pop() if lines and lines[-1].strip() else None   # the bytes after the last newline, if any
    events = [_event(line, path, number) for number, line in enumerate(lines, start=1) if line.strip()]
    if cut is not None:
        try:
            events.append(_event(cut, path, len(lines) + 1))
        except RecordingError:
            log.warning(f"{path}:{len(lines) + 1}: the last line is cut (the run was stopped while writing "
                        "it); skipped")
    if not events or events[0]["event"] != "start":
        raise RecordingError("not a skilldsl trace (it does not begin with a start event)", str(path), 1, 1)
    return Trace(path, events)


def _event(line: bytes, path: Path, number: int) -> dict[str, Any]:
    try:
        event = json.loads(line.decode("utf-8"))
    except UnicodeDecodeError:
        raise RecordingError("not a JSON trace event (not UTF-8 text)", str(path), number, 1) from None
    except json.JSONDecodeError as error:
        raise RecordingError(f"not a JSON trace event ({error.msg})", str(path), number, error.colno) from None
    if not isinstance(event, dict) or "event" not in event:
        raise RecordingError('not a trace event (no "event" field)', str(path), number, 1)
    return event
