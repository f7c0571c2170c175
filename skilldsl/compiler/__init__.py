"""Compiling a validated task into a py_trees tree.

    compiled = compile_task(load_task("tasks/pour_drink.task"), params={"drink": 3})
    result = skilldsl.runtime.run(compiled.tree, compiled.context(robot))

Modules: :mod:`~skilldsl.compiler.tree` (composites, decorators, subtrees, hooks, parameter scopes),
:mod:`~skilldsl.compiler.leaves` (conditions, skills, actions and the other leaves),
:mod:`~skilldsl.compiler.policy` (the BLS ``predict`` and ``learn`` nodes), :mod:`~skilldsl.compiler.display`
(text drawings of a compiled tree for ``skilldsl show``).
"""

from skilldsl.compiler.tree import CompiledTask, Compiler, compile_task

__all__ = ["CompiledTask", "Compiler", "compile_task"]
