"""The run's JSON-lines trace: node paths, the tree outline, JSON renderings of values, the trace file."""

from __future__ import annotations

import contextlib
import json
import math
import os
import time
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import numpy as np
import py_trees

from skilldsl.errors import UserError
from skilldsl.files.inputs import is_dir
from skilldsl.files.outputs import check_output, same_file
from skilldsl.geometry import Pose
from skilldsl.nodes.base import Leaf

#: the name a trace already at the path gets while a new run writes it: ``run.jsonl`` -> ``run.jsonl.previous``
PREVIOUS_SUFFIX = ".previous"
#: most wall time between two syncs of the trace to disk [s]
SYNC_SECONDS = 1.0


def node_paths(root: py_trees.behaviour.Behaviour) -> dict[Any, str]:
    """Unique slash-separated paths of node names (``#2`` etc. for repeated sibling names)."""
    paths = {root.id: root.name}
    stack = [root]
    while stack:
        node = stack.pop()
        seen: dict[str, int] = {}
        for child in node.children:
            seen[child.name] = seen.get(child.name, 0) + 1
            suffix = f"#{seen[child.name]}" if seen[child.name] > 1 else ""
            paths[child.id] = f"{paths[node.id]}/{child.name}{suffix}"
            stack.append(child)
    return paths


def tree_outline(root: py_trees.behaviour.Behaviour, paths: dict[Any, str]) -> list[dict[str, Any]]:
    """Every node depth-first, children in order: its path, depth (the root's is 0), class and (for leaves)
    kind."""
    outline, stack = [], [(root, 0)]
    while stack:
        node, depth = stack.pop()
        entry = {"node": paths[node.id], "depth": depth, "type": type(node).__name__}
        if isinstance(node, Leaf):
            entry["kind"] = node.kind
        outline.append(entry)
        stack.extend((child, depth + 1) for child in reversed(node.children))
    return outline


def to_json(value: Any) -> Any:
    """A JSON-compatible rendering of blackboard values (poses, arrays, numbers, containers)."""
    if isinstance(value, Pose):
        return {"position": value.position.tolist(), "quaternion": value.quaternion.tolist()}
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    if isinstance(value, (str, int, float, bool)) or value is None:
        return value
    if isinstance(value, dict):
        return {str(k): to_json(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [to_json(v) for v in value]
    return repr(value)


def strict_json(value: Any) -> Any:
    """``value`` with every non-finite float replaced by its name ("inf", "-inf", "nan"): strict JSON
    parsers (jq, browsers) reject the ``Infinity`` and ``NaN`` that :func:`json.dumps` writes by default."""
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    if isinstance(value, dict):
        return {k: strict_json(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [strict_json(v) for v in value]
    return value


def previous_path(path: str | Path) -> Path:
    """Where the trace already at ``path`` is kept while a new run writes ``path``: ``path.previous``."""
    path = Path(path)
    return path.with_name(path.name + PREVIOUS_SUFFIX)


def check_trace_output(path: str | Path, inputs: Iterable = (), make_parents: bool = False) -> Path:
    """``path`` as a Path once a trace can be written there (:func:`~skilldsl.files.outputs.check_output`) and
    the trace already there can be kept at :func:`previous_path` without overwriting any of ``inputs``
    (UserError otherwise)."""
    path = check_output(path, inputs, make_parents)
    previous = previous_path(path)
    for item in inputs:
        if item is not None and same_file(previous, item):
            raise UserError(f"the trace already at {path} would be kept as {previous}, which is one of the inputs "
                            f"({item}); choose another trace path", str(path))
    if is_dir(previous):
        raise UserError(f"the trace already at {path} would be kept as {previous}, which is a directory",
                        str(path))
    return path


class TraceSink:
    """Writes events as JSON lines to ``path`` (or discards them when there is no path), as the run goes.

    The file is written where it is asked for, not renamed into place at the end, one line per event, each
    handed to the OS as it is written (one ``write``; the file is unbuffered): ``tail -f`` follows it, and a run
    killed however (SIGKILL, the OOM killer) leaves every event written before the kill, and at most its last
    line cut if the kill came in the middle of that write (readers skip it:
    :func:`skilldsl.replay.trace.read_trace`). :meth:`flush` (the loop calls it after every tick) syncs the
    file to disk when :data:`SYNC_SECONDS` of wall time have passed since the last sync, and the end syncs it:
    a power cut loses at most the events of the last second or so.

    A trace already at ``path`` is kept at :func:`previous_path` (``T.previous``, replacing an older one) when
    the first event is written, so a run stopped before it (a SIGTERM in that instant, an error in setting up)
    leaves the previous trace where it was and no file, not an empty one.
    """

    #: the file's buffer size (0: every event is written at once; ``benchmarks/bench_trace_flush.py`` measures it)
    BUFFERING = 0

    def __init__(self, path: str | Path | None):
        self.path = None if path is None else Path(path)
        self.file = None
        self._synced = 0.0
        self._devnull = self.path is not None and os.path.realpath(self.path) == os.path.realpath(os.devnull)

    def __enter__(self) -> TraceSink:
        if self.path is not None:
            check_output(self.path, make_parents=True)
        return self

    def __call__(self, event: dict[str, Any]) -> None:
        if self.path is None:
            return
        if self.file is None:
            self.file = self._open()
        line = json.dumps(strict_json(event), default=repr, allow_nan=False)
        self.file.write(line.encode("utf-8") + b"\n")

    def flush(self) -> None:
        """Hand the events written so far to the OS (written already unless buffered), and sync them to disk
        when the last sync is :data:`SYNC_SECONDS` old."""
        if self.file is None:
            return
        self.file.flush()
        if time.monotonic() - self._synced >= SYNC_SECONDS:
            self._sync()

    def __exit__(self, *exc) -> None:
        if self.file is not None:
            try:
                self.file.flush()
                self._sync()
            finally:
                self.file.close()

    def _open(self):
        """The trace file, the previous one kept aside first; created anew (a link at ``path`` is moved aside
        with it, the file it points to never written)."""
        if self._devnull:
            return open(os.devnull, "wb", buffering=self.BUFFERING)  # noqa: SIM115 - closed in __exit__
        try:
            if os.path.lexists(self.path):
                os.replace(self.path, previous_path(self.path))
            flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_CLOEXEC", 0)
            file = os.fdopen(os.open(self.path, flags, 0o666), "wb", buffering=self.BUFFERING)
        except OSError as error:
            raise UserError(f"cannot write the trace: {error.strerror or error}", str(self.path)) from None
        _sync_folder(self.path.parent)   # the new name (and the previous one's) survive a power cut too
        return file

    def _sync(self) -> None:
        if not self._devnull:
            with contextlib.suppress(OSError):   # a file system without fsync: flushed is all there is
                os.fsync(self.file.fileno())
        self._synced = time.monotonic()


def _sync_folder(folder: Path) -> None:
    with contextlib.suppress(OSError):
        descriptor = os.open(folder, os.O_RDONLY)
        try:
            os.fsync(descriptor)
        finally:
            os.close(descriptor)
