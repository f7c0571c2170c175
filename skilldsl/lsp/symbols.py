"""What a name in a task file stands for, with the documentation hover shows and completion lists.

Node kinds are documented by their declarations (skilldsl.lang.kinds), expression functions by their signatures,
declarations (parameters, markers, skills, subtrees, policies) by how they are declared.
"""

from __future__ import annotations

from dataclasses import dataclass

from skilldsl.lang import ast
from skilldsl.lang.expressions import FUNCTIONS, METHODS, PREDICATES
from skilldsl.lang.format import format_param
from skilldsl.lang.kinds import node_kinds as declared_kinds
from skilldsl.lsp.analysis import blackboard_keys


@dataclass(frozen=True)
class Symbol:
    """A name and what it is: ``kind`` (node kind, function, method, param, marker, skill, subtree,
    policy, blackboard), a one-line ``detail`` and markdown ``doc``; ``span`` is where it is declared."""

    name: str
    kind: str
    detail: str
    doc: str = ""
    span: ast.Span | None = None


def node_kinds() -> list[Symbol]:
    """Every node kind of :mod:`skilldsl.lang.kinds` (a plugin's too), documented by its declaration."""
    return [Symbol(kind.keyword, "node kind", f"{kind.signature} (node)", kind.documentation)
            for kind in declared_kinds().values()]


def hooks() -> list[Symbol]:
    """The pre-conditions and post-actions any node may carry, under their .task names (``skip_if``) and
    their YAML keys (``_skip_if``)."""
    symbols = []
    for kind in ast.HOOK_KINDS:
        what = "pre-condition" if kind in ast.PRE_CONDITIONS else "annotation" if kind in ast.ANNOTATIONS \
            else "post-action"
        argument = "condition" if kind in ast.PRE_CONDITIONS else "after" if kind in ast.ANNOTATIONS \
            else "bb.name = value, ..."
        for name in (kind, f"_{kind}"):
            symbols.append(Symbol(name, what, f"@{kind}({argument})", ast.HOOK_DOCS[kind]))
    return symbols


def functions() -> list[Symbol]:
    symbols = []
    for name, signatures in FUNCTIONS.items():
        overloads = [f"{name}({', '.join(s.params)}) -> {s.result}" for s in signatures]
        what = "predicate (reads the robot)" if name in PREDICATES else "function"
        symbols.append(Symbol(name, "function", overloads[0], f"{what}: " + "; ".join(f"`{o}`" for o in overloads)))
    return symbols


def methods() -> list[Symbol]:
    symbols = []
    for (receiver, name), signatures in METHODS.items():
        overloads = [f"{receiver}.{name}({', '.join(s.params)}) -> {s.result}" for s in signatures]
        symbols.append(Symbol(name, "method", overloads[0], "; ".join(f"`{o}`" for o in overloads)))
    return symbols


def declarations(task: ast.Task | None) -> list[Symbol]:
    """Every name ``task`` declares (its includes' too when merged), subtree parameters last."""
    if task is None:
        return []
    symbols = [_param(p, "param") for p in task.params]
    symbols += [Symbol(m.name, "marker", f"marker {m.name} = {m.marker_id}", "ArUco marker", m.span)
                for m in task.markers]
    symbols += [Symbol(s.name, "skill", f"skill {s.name}: {s.path}" + (f" ({s.encoder})" if s.encoder else ""),
                       f"skill folder `{s.path}`" + (f", encoder `{s.encoder}`" if s.encoder else ""), s.span)
                for s in task.skills]
    symbols += [Symbol(s.name, "subtree", f"subtree {s.name}({', '.join(format_param(p) for p in s.params)})",
                       "subtree", s.span) for s in task.subtrees]
    symbols += [Symbol(p.name, "policy", f"policy {p.name} -> {', '.join(p.outputs)}", "BLS policy", p.span)
                for p in task.policies]
    symbols += [_param(p, f"parameter of subtree {s.name}") for s in task.subtrees for p in s.params
                if p.port is None]
    entries = [Symbol(f"bb.{e.name}", "blackboard", f"bb.{format_param(e)}", "declared blackboard entry", e.span)
               for e in task.blackboard]
    entries += [Symbol(f"bb.{p.name}", "blackboard", f"bb.{p.name}: {p.type}", f"{p.port} port of subtree {s.name}",
                       p.span) for s in task.subtrees for p in s.ports]
    declared = {e.name for e in entries}
    symbols += entries
    symbols += [Symbol(f"bb.{key}", "blackboard", f"bb.{key}", "blackboard variable", span)
                for key, span in blackboard_keys(task).items() if f"bb.{key}" not in declared]
    return symbols


def lookup(name: str, task: ast.Task | None) -> Symbol | None:
    """What ``name`` stands for: a declaration first (it may shadow a function), then a node kind, a
    function or a method; None when it names nothing known."""
    for symbol in (*declarations(task), *node_kinds(), *hooks(), *functions(), *methods()):
        if symbol.name == name:
            return symbol
    return None


def _param(p: ast.Param, what: str) -> Symbol:
    return Symbol(p.name, "param", f"{what} {format_param(p)}", f"{what}, type `{p.type}`", p.span)
