"""The size of a tree once its subtree calls are expanded, found without expanding it.

A subtree that calls another twice, a few levels deep, is a short file whose tree has millions of nodes; 40
chained subtrees of 50 decorators each nest 2,000 deep. The compiler expands every call, so both are refused
at validation (``skilldsl check`` finds them) rather than growing to gigabytes or overflowing the stack.
Sizes are computed per subtree from its body's own nodes and calls, subtrees before their callers.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from skilldsl.lang import ast
from skilldsl.lang.errors import Reporter

#: Most behaviour-tree nodes once every subtree call is expanded.
MAX_EXPANDED_NODES = 50_000
#: Deepest nesting of behaviour-tree nodes once every subtree call is expanded.
MAX_EXPANDED_DEPTH = 200


@dataclass
class _Body:
    """A tree's own node count and depth, and its subtree calls with the depth at which each is made."""

    nodes: int = 0
    depth: int = 0
    calls: list[tuple[int, ast.SubtreeCall]] = field(default_factory=list)


def _measure(root: ast.TreeNode) -> _Body:
    body = _Body()
    stack = [(root, 1)]
    while stack:
        node, depth = stack.pop()
        body.nodes += 1
        body.depth = max(body.depth, depth)
        if isinstance(node, ast.SubtreeCall):
            body.calls.append((depth, node))
        stack.extend((child, depth + 1) for child in node.children_nodes() if isinstance(child, ast.TreeNode))
    return body


def expanded_size(task: ast.Task) -> dict[str, tuple[int, int]]:
    """Subtree name (and ``""`` for the task's tree) -> (nodes, depth) once expanded. Calls of unknown
    subtrees count as leaves; a call that closes a cycle (reported elsewhere) counts as a leaf too."""
    bodies = {s.name: _measure(s.body) for s in task.subtrees if s.body is not None}
    if task.tree is not None:
        bodies[""] = _measure(task.tree)
    sizes: dict[str, tuple[int, int]] = {}
    for start in bodies:
        stack, on_path = [start], {start}
        while stack:  # iterative post-order: a subtree's size once all its callees' are known
            name = stack[-1]
            pending = [c.subtree for _, c in bodies[name].calls
                       if c.subtree in bodies and c.subtree not in sizes and c.subtree not in on_path]
            if pending:
                stack.append(pending[0])
                on_path.add(pending[0])
                continue
            stack.pop()
            on_path.discard(name)
            body = bodies[name]
            nodes, depth = body.nodes, body.depth
            for at, call in body.calls:
                callee_nodes, callee_depth = sizes.get(call.subtree, (0, 0))
                nodes += callee_nodes
                depth = max(depth, at + callee_depth)
            sizes[name] = (nodes, depth)
    return sizes


def check_expanded_size(task: ast.Task, reporter: Reporter) -> bool:
    """Report the task's tree (at its root) when it expands beyond MAX_EXPANDED_NODES or _DEPTH; whether it
    is within both."""
    if task.tree is None:
        return True
    nodes, depth = expanded_size(task)[""]
    if nodes > MAX_EXPANDED_NODES:
        reporter.error(f"the tree expands to {nodes} nodes once its subtree calls are expanded (at most "
                       f"{MAX_EXPANDED_NODES})", task.tree.span,
                       "a subtree calling subtrees that call subtrees doubles the tree at every level")
    if depth > MAX_EXPANDED_DEPTH:
        reporter.error(f"the tree nests {depth} levels deep once its subtree calls are expanded (at most "
                       f"{MAX_EXPANDED_DEPTH})", task.tree.span)
    return nodes <= MAX_EXPANDED_NODES and depth <= MAX_EXPANDED_DEPTH
