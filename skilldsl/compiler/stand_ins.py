"""Stand-ins for the actions of modules a task imports but that were not imported (an untrusted file), so that
``skilldsl show`` draws the whole tree without running anyone's code. A stand-in fails if it is ever ticked."""

from __future__ import annotations

import py_trees

from skilldsl.lang import ast, registry


class NotImported(py_trees.behaviour.Behaviour):
    """The leaf of an action whose module was not imported: drawn as ``NAME (not imported)``, FAILURE if ticked."""

    def __init__(self, action: str):
        super().__init__(f"{action} (not imported)")
        self.action = action

    def update(self) -> py_trees.common.Status:
        self.feedback_message = f"action '{self.action}' is not available: its module was not imported"
        return py_trees.common.Status.FAILURE


def with_stand_ins(task: ast.Task) -> dict[str, registry.ActionSpec]:
    """The actions ``task`` can use (the program's and its imported plugins'), plus a stand-in for each action it
    calls that none of them has. Every argument of a stand-in is an input port: nothing about it is known, so
    nothing is evaluated before a run."""
    known = registry.actions(registry.plugins_of(task))
    arguments: dict[str, set[str]] = {}
    for root in (task.tree, *(subtree.body for subtree in task.subtrees)):
        for node in root.walk() if root is not None else ():
            if isinstance(node, ast.ActionCall) and node.action not in known:
                arguments.setdefault(node.action, set()).update(option.name for option in node.args)
    stand_ins = {name: registry.ActionSpec(name, factory=lambda _name=name, **_: NotImported(_name),
                                           inputs=dict.fromkeys(sorted(names), "any"))
                 for name, names in arguments.items()}
    return {**known, **stand_ins}
