"""Go to definition: where the name or path under the cursor is declared.

A path string of an ``include`` leads to the included file, that of a skill's ``path`` to the folder's
skill.yaml; a declared name (subtree, parameter, marker, skill, policy, blackboard variable) to its
declaration, in this file or an included one.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from skilldsl.lang import ast
from skilldsl.lsp.analysis import Analysis
from skilldsl.lsp.symbols import declarations


@dataclass(frozen=True)
class Target:
    """A file and, when known, the span to select in it (None: the start of the file)."""

    path: Path
    span: ast.Span | None = None


def definition(analysis: Analysis, line: int, column: int) -> Target | None:
    """The definition of what is at 1-based ``line``/``column``, or None."""
    task = analysis.task
    if task is None:
        return None
    folder = analysis.path.parent
    for written, target in _path_strings(task, analysis.path):
        if _on(analysis.line(line), written, column):
            return Target(_skill_file(folder / target) if (folder / target).is_dir() else folder / target)
    found = analysis.word_at(line, column)
    if found is None:
        return None
    word, _ = found
    candidates = [s for s in declarations(task) if s.name == word and s.span is not None]
    if not candidates:
        return None
    # a subtree parameter shadows the task's names inside its own subtree
    inner = [s for s in candidates if _inside_subtree(task, s, line, analysis.path)]
    symbol = (inner or candidates)[0]
    return Target(Path(symbol.span.path), symbol.span)


def _path_strings(task: ast.Task, path: Path):
    """(path as written in this file, path relative to its folder) of its includes and skill folders."""
    for include in task.includes:
        yield include.path, include.path
    for skill in task.skills:
        if skill.span is not None and Path(skill.span.path) == path:
            yield skill.path, skill.path


def _on(text: str, written: str, column: int) -> bool:
    start = text.find(written)
    while start >= 0:
        if start + 1 <= column <= start + len(written) + 1:
            return True
        start = text.find(written, start + 1)
    return False


def _skill_file(folder: Path) -> Path:
    return folder / "skill.yaml" if (folder / "skill.yaml").is_file() else folder


def _inside_subtree(task: ast.Task, symbol, line: int, path: Path) -> bool:
    """Whether ``symbol`` is a parameter of the subtree (of this file) whose lines hold ``line``."""
    for subtree in task.subtrees:
        if symbol.span in [p.span for p in subtree.params] and subtree.span and Path(subtree.span.path) == path:
            end = subtree.body.span.end_line if subtree.body and subtree.body.span else None
            if subtree.span.line <= line <= (end or subtree.span.line):
                return True
    return False
