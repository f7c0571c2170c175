"""Text drawings of a compiled tree for ``skilldsl show``: ``ascii`` (7-bit) and ``unicode`` (box drawing).

py_trees' ascii and unicode trees differ only in their status marks; these differ in the drawing itself::

    unicode                                   ascii
    {→} POUR_DRINK                            {-} POUR_DRINK
    ├── ● pick                                |-- --> pick
    └── [?] see                               `-- [o] see
        └── ◯ marker_visible(box)                 `-- -?- marker_visible(box)

Composites show their semantics (``{}`` memory, ``[]`` reactive), parallels their policy.
"""

from __future__ import annotations

import py_trees

from skilldsl.nodes.parallel import SuccessOnAll, SuccessOnOne, ThresholdParallel

GLYPHS = {
    "unicode": {"tee": "├── ", "last": "└── ", "pipe": "│   ", "sequence": "→", "fallback": "?",
                "parallel": "⇉", "decorator": "◇", "condition": "◯", "action": "●"},
    "ascii": {"tee": "|-- ", "last": "`-- ", "pipe": "|   ", "sequence": "-", "fallback": "o",
              "parallel": "/_/", "decorator": "-^-", "condition": "-?-", "action": "-->"},
}


def text_tree(root: py_trees.behaviour.Behaviour, style: str = "unicode") -> str:
    """The tree under ``root`` drawn in ``style`` (``unicode`` or ``ascii``), one node per line."""
    glyphs = GLYPHS[style]
    lines = [label(root, glyphs)]
    stack = [(child, "", index == len(root.children) - 1) for index, child in enumerate(root.children)][::-1]
    while stack:
        node, prefix, last = stack.pop()
        lines.append(prefix + glyphs["last" if last else "tee"] + label(node, glyphs))
        inner = prefix + ("    " if last else glyphs["pipe"])
        children = node.children
        stack.extend((child, inner, index == len(children) - 1) for index, child in reversed(list(enumerate(children))))
    return "\n".join(lines) + "\n"


def label(node: py_trees.behaviour.Behaviour, glyphs: dict[str, str]) -> str:
    """The node's kind symbol and name (and a parallel's policy)."""
    if isinstance(node, py_trees.composites.Sequence | py_trees.composites.Selector):
        symbol = glyphs["sequence" if isinstance(node, py_trees.composites.Sequence) else "fallback"]
        return ("{%s}" if node.memory else "[%s]") % symbol + f" {node.name}"
    if isinstance(node, py_trees.composites.Parallel):
        return f"{glyphs['parallel']} {node.name} ({policy_label(node)})"
    if isinstance(node, py_trees.decorators.Decorator):
        return f"{glyphs['decorator']} {node.name}"
    kind = "condition" if getattr(node, "kind", None) == "condition" else "action"
    return f"{glyphs[kind]} {node.name}"


def policy_label(node: py_trees.composites.Parallel) -> str:
    """``all``, ``one`` or ``success >= N, failure >= M`` for a skilldsl parallel; py_trees' policy name else."""
    policy = node.policy
    if isinstance(policy, SuccessOnAll | SuccessOnOne):
        return "all" if isinstance(policy, SuccessOnAll) else "one"
    if isinstance(node, ThresholdParallel):
        return f"success >= {policy.success}, failure >= {policy.failure_threshold(len(node.children))}"
    return type(policy).__name__
