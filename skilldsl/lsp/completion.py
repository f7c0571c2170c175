"""Completion candidates at a position, from the text before the cursor on its line (both syntaxes).

- after ``bb.``: the blackboard variables the task writes or reads;
- after a ``.`` that follows an expression: the pose methods;
- after ``skill``, ``subtree``, ``predict``/``learn``, ``action`` (``skill:`` ... in YAML): the declared
  skills, subtrees, policies, registered actions;
- inside the parentheses of ``skill NAME(`` or ``subtree NAME(``: the call's keyword arguments;
- after ``@``: the pre-conditions and post-actions (``skip_if``, ``on_success`` ...);
- anywhere else: node kinds, parameters, markers, functions.
"""

from __future__ import annotations

import re

from skilldsl.lang import ast
from skilldsl.lang.registry import actions, conditions, plugins_of
from skilldsl.lsp.analysis import Analysis
from skilldsl.lsp.symbols import Symbol, declarations, functions, hooks, methods, node_kinds

_BLACKBOARD = re.compile(r"\bbb\.(\w*)$")
_HOOK = re.compile(r"@(\w*)$")
_METHOD = re.compile(r"[\w)]\.(\w*)$")
_AFTER_KEYWORD = re.compile(r"\b(skill|subtree|predict|learn|action)(?::\s*|\s+)(\w*)$")
_IN_CALL = re.compile(r"\b(skill|subtree)\s+(\w+)\s*\(([^()]|\([^()]*\))*$")
_ARGUMENT_NAME = re.compile(r"[(,]\s*\w*$")  # where a keyword argument's name goes
_KEYWORD_KINDS = {"skill": "skill", "subtree": "subtree", "predict": "policy", "learn": "policy"}
#: Keyword arguments of every skill call, besides its encoder's own generation parameters.
SKILL_CALL_ARGUMENTS = ("goal", "start", "duration")


def complete(analysis: Analysis, line: int, column: int) -> list[Symbol]:
    """Candidates for the word being typed at 1-based ``line``/``column`` (the editor filters by prefix)."""
    before = analysis.text_before(line, column)
    task = analysis.task
    if _BLACKBOARD.search(before):
        return [s for s in declarations(task) if s.kind == "blackboard"]
    if _HOOK.search(before):
        return [s for s in hooks() if not s.name.startswith("_")]
    if (call := _IN_CALL.search(before)) and _ARGUMENT_NAME.search(before):
        return _call_arguments(call.group(1), call.group(2), task)
    if keyword := _AFTER_KEYWORD.search(before):
        return _after_keyword(keyword.group(1), task)
    if _METHOD.search(before):
        return methods()
    values = [s for s in declarations(task) if s.kind in ("param", "marker")]
    registered = [Symbol(c.name, "condition", f"{c.name}({', '.join(c.params)}) -> bool", c.doc)
                  for c in conditions(plugins_of(task)).values()]
    return [*node_kinds(), *values, *functions(), *registered]


def _after_keyword(keyword: str, task: ast.Task | None) -> list[Symbol]:
    if keyword == "action":
        return [Symbol(a.name, "action", f"action {a.name}({', '.join(a.params)})", a.doc)
                for a in actions(plugins_of(task)).values()]
    return [s for s in declarations(task) if s.kind == _KEYWORD_KINDS[keyword]]


def _call_arguments(keyword: str, name: str, task: ast.Task | None) -> list[Symbol]:
    if task is None:
        return []
    if keyword == "subtree":
        subtree = next((s for s in task.subtrees if s.name == name), None)
        return [Symbol(p.name, "argument", f"{p.port + ' ' if p.port else ''}{p.name}: {p.type}",
                       f"{p.port + ' port' if p.port else 'parameter'} of subtree {name}"
                       + (" (connect it: name = bb.entry)" if p.port in ("out", "inout") else ""), p.span)
                for p in (subtree.params if subtree else ())]
    skill = next((s for s in task.skills if s.name == name), None)
    arguments = [*SKILL_CALL_ARGUMENTS, *_generation_params(skill.encoder if skill else None)]
    return [Symbol(a, "argument", f"{a} =", f"argument of skill {name}") for a in dict.fromkeys(arguments)]


def _generation_params(encoder: str | None) -> tuple[str, ...]:
    """Per-call parameters of a skill with ``encoder`` (those of every skill when it is not known)."""
    from skilldsl.encoders.params import SKILL_CALL_PARAMS, encoder_spec, known_encoder

    if encoder is not None and known_encoder(encoder):
        return tuple(encoder_spec(encoder).skill_call_params())
    return tuple(param.name for param in SKILL_CALL_PARAMS)
