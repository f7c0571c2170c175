"""One document as the language server sees it: its diagnostics and the declarations it can use.

The diagnostics are those of ``skilldsl check`` on the editor's text (includes and skill folders are read
from disk, relative to the document), with one difference: unless the workspace is trusted, an ``import
MODULE`` of a module that is not an installed plugin (or part of skilldsl) is not run - opening a file must
not run code from the folder it came from - and a warning at the import says so. The declarations are the
task's after merging its includes when it validates, else the document's own when it parses at all, else none.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

from skilldsl.lang import ast
from skilldsl.lang.errors import Diagnostic, Reporter, TaskError
from skilldsl.lang.loader import ImportPolicy, load_task, parse_text

#: what an untrusted workspace's imports get: installed plugins and skilldsl's modules only, a warning at the others
UNTRUSTED = ImportPolicy(trusted=False, severity="warning", why="the workspace is not trusted",
                         hint='its actions and conditions are not checked; to import it, trust the workspace: the '
                              'server\'s initialization option {"trust": true} (docs/editors.md)')
_WORD = re.compile(r"[A-Za-z_][A-Za-z0-9_]*(?:\.[A-Za-z_][A-Za-z0-9_]*)*")


@dataclass
class Analysis:
    """``text`` of the task file ``path``, its ``diagnostics`` and its ``task`` (None when unparsable)."""

    path: Path
    text: str
    diagnostics: list[Diagnostic] = field(default_factory=list)
    task: ast.Task | None = None

    @property
    def lines(self) -> list[str]:
        return self.text.splitlines()

    def line(self, number: int) -> str:
        """Source line ``number`` (1-based), empty beyond the end."""
        lines = self.lines
        return lines[number - 1] if 1 <= number <= len(lines) else ""

    def word_at(self, line: int, column: int) -> tuple[str, int] | None:
        """The dotted identifier (``pick``, ``bb.tries``) under or just before 1-based ``column``, with the
        column it starts at; None when there is none."""
        text = self.line(line)
        for match in _WORD.finditer(text):
            if match.start() + 1 <= column <= match.end() + 1:
                return match.group(), match.start() + 1
        return None

    def text_before(self, line: int, column: int) -> str:
        return self.line(line)[: max(0, column - 1)]


def analyse(path: str | Path, text: str, trusted: bool = False) -> Analysis:
    """Diagnostics and declarations of ``text``, the editor's content of the task file ``path``; the task's
    imports run only if the workspace is ``trusted`` or they are installed plugins (see the module doc)."""
    path = Path(path)
    analysis = Analysis(path, text)
    reporter = Reporter()
    try:
        analysis.task = load_task(path, text, trusted=True if trusted else UNTRUSTED, reporter=reporter)
        analysis.diagnostics = list(reporter.diagnostics)   # its warnings
    except TaskError as error:
        analysis.diagnostics = list(error.diagnostics)
        analysis.task = parse_text(text, str(path), Reporter())
    except (RecursionError, MemoryError):
        analysis.diagnostics = [Diagnostic("input too large or too deeply nested", ast.Span(str(path), 1, 1))]
    return analysis


def walk(node: ast.Node | None):
    """``node`` and every AST node below it, depth first."""
    stack = [node] if node is not None else []
    while stack:
        current = stack.pop()
        yield current
        stack.extend(reversed(list(current.children_nodes())))


def blackboard_keys(task: ast.Task | None) -> dict[str, ast.Span | None]:
    """Every blackboard variable the task writes (``set``, policy outputs) or reads, with where it is first
    written (else first read)."""
    if task is None:
        return {}
    written: dict[str, ast.Span | None] = {}
    read: dict[str, ast.Span | None] = {}
    for policy in task.policies:
        for output in policy.outputs:
            written.setdefault(output.removeprefix("bb."), policy.span)
    for root in (task.tree, *(s.body for s in task.subtrees), *task.params, *task.policies):
        for node in walk(root):
            if isinstance(node, ast.SetBlackboard):
                written.setdefault(node.key.removeprefix("bb."), node.span)
            elif isinstance(node, ast.Hook):
                for option in node.assignments:
                    written.setdefault(option.name, option.span)
            elif isinstance(node, ast.Blackboard):
                read.setdefault(node.name.removeprefix("bb."), node.span)
    return {**read, **written}
