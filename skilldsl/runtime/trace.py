"""The run's JSON-lines trace: node paths, the tree outline, JSON renderings of values, the trace file."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import py_trees

from skilldsl.files.outputs import AtomicFile, check_output
from skilldsl.geometry import Pose
from skilldsl.nodes.base import Leaf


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


class TraceSink:
    """Writes events as JSON lines to ``path`` (or discards them when there is no path).

    The file appears when the run ends, also when it ends with an exception (the summary is written first):
    until then the events go to a temporary file next to it (:class:`skilldsl.files.outputs.AtomicFile`). A run
    stopped before its first event (a SIGTERM in the instant the file opens) leaves no file, not an empty one.
    """

    def __init__(self, path: str | Path | None):
        self.path = None if path is None else Path(path)
        self.output = None
        self.file = None

    def __enter__(self) -> TraceSink:
        if self.path is not None:
            check_output(self.path, make_parents=True)
            self.output = AtomicFile(self.path, keep_partial=True)
            self.file = self.output.__enter__()
        return self

    def __call__(self, event: dict[str, Any]) -> None:
        if self.file is not None:
            line = json.dumps(strict_json(event), default=repr, allow_nan=False)
            self.file.write(line.encode("utf-8") + b"\n")

    def flush(self) -> None:
        if self.file is not None:
            self.file.flush()

    def __exit__(self, *exc) -> None:
        if self.output is not None:
            self.output.keep_partial = self.file.tell() > 0
            self.output.__exit__(*exc)
