"""A task's tree as text with each node's final status and message in a run (``skilldsl show --status``)."""

from __future__ import annotations

import py_trees

from skilldsl.replay.recording import RecordingError
from skilldsl.replay.trace import Trace
from skilldsl.runtime.trace import node_paths


def status_tree(root: py_trees.behaviour.Behaviour, trace: Trace) -> str:
    """``root``'s tree drawn with box-drawing characters, every node followed by ``[STATUS]`` and its last
    feedback message in ``trace``. A trace of another tree (a node path this tree lacks) is refused."""
    paths = node_paths(root)
    state = trace.final_state()
    foreign = sorted(set(state) - set(paths.values()))
    if foreign:
        raise RecordingError(f"node {foreign[0]!r} of the trace is not in this task's tree; was the trace "
                             "recorded from another task?", str(trace.path))
    lines: list[str] = []

    def draw(node, lead: str, branch: str) -> None:
        status, message = state.get(paths[node.id], ("INVALID", ""))
        lines.append(f"{lead}{branch}{node.name} [{status}]" + (f" -- {message}" if message else ""))
        below = lead + ("" if not branch else "    " if branch == "└── " else "│   ")
        for index, child in enumerate(node.children):
            draw(child, below, "└── " if index == len(node.children) - 1 else "├── ")

    draw(root, "", "")
    return "\n".join(lines) + "\n"
