"""Comments of a task file, kept by ``skilldsl fmt`` in either syntax.

The AST keeps no comments; :func:`attach` ties each comment to the declaration or tree node that follows it
(a comment at the end of a line to that line's node), so the printers of :mod:`skilldsl.lang.format` write it
above that anchor, in the output's syntax. Comments after the last anchor end the output.
"""

from __future__ import annotations

import re
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass, field

from skilldsl.lang import ast


@dataclass
class Comments:
    """Comment lines (without their ``#``) by the id of the AST object they are written above, those before
    the task's name and those that end the file."""

    above: dict[int, list[str]] = field(default_factory=dict)
    head: list[str] = field(default_factory=list)
    end: list[str] = field(default_factory=list)

    #: comment blocks written into YAML as placeholder keys, then turned back into comments (:meth:`restore`)
    placed: list[list[str]] = field(default_factory=list)

    def take(self, anchor, pad: str = "") -> list[str]:
        """The comment lines to write above ``anchor`` (each once), indented by ``pad``."""
        return [f"{pad}#{text}" for text in self.above.pop(id(anchor), [])]

    def rest(self) -> list[str]:
        """The comment lines no printed anchor took, then those that end the file."""
        left = [text for block in self.above.values() for text in block]
        self.above.clear()
        return [f"#{text}" for text in (*left, *self.end)]

    def yaml_key(self, *anchors) -> dict:
        """A placeholder entry to put first in the YAML mapping of ``anchors``, where their comments go."""
        lines = [text for anchor in anchors for text in self.above.pop(id(anchor), [])]
        if not lines:
            return {}
        self.placed.append(lines)
        return {f"{_PLACEHOLDER}{len(self.placed) - 1}": 0}

    def restore(self, text: str) -> str:
        """YAML ``text`` with its placeholder entries turned into the comments they stand for (above a list
        item when the placeholder began one)."""
        out: list[str] = []
        item_pad = None  # the indentation of a "- " that a placeholder took from the next line
        for line in text.splitlines():
            found = _PLACEHOLDER_LINE.match(line)
            if found:
                pad, dash, index = found.group(1), found.group(2), int(found.group(3))
                out += [f"{pad}#{comment}" for comment in self.placed[index]]
                item_pad = pad if dash else item_pad
            elif item_pad is not None:
                out.append(f"{item_pad}- {line[len(item_pad) + 2:]}")
                item_pad = None
            else:
                out.append(line)
        head = [f"#{text}" for text in self.head]
        return "\n".join([*head, *out, *self.rest()]) + "\n"


_PLACEHOLDER = "__skilldsl_comment_"
_PLACEHOLDER_LINE = re.compile(rf"^(\s*)(- )?{_PLACEHOLDER}(\d+): 0$")


def scan(text: str, syntax: str = "task") -> list[tuple[int, str]]:
    """(1-based line, text after ``#``) of every comment of ``text``: a ``#`` outside quotes (in YAML only at
    the start of a line or after a blank, YAML's rule)."""
    found = []
    for number, line in enumerate(text.splitlines(), start=1):
        quote = None
        for index, char in enumerate(line):
            if quote:
                if char == quote and line[index - 1] != "\\":
                    quote = None
            elif char in "\"'":
                quote = char
            elif char == "#" and (syntax == "task" or index == 0 or line[index - 1].isspace()):
                found.append((number, line[index + 1:].rstrip()))
                break
    return found


def anchors(task: ast.Task) -> list:
    """The declarations and tree nodes of ``task`` that comments can be written above, in source order."""
    items = [*task.includes, *task.imports, *task.params, *task.markers, *task.blackboard, *task.skills,
             *task.policies]
    roots = [task.tree, *(s.body for s in task.subtrees)]
    items += list(task.subtrees)
    for root in roots:
        if root is not None:
            items += [n for n in root.walk() if isinstance(n, ast.TreeNode)]
    placed = [a for a in items if a.span is not None]
    return sorted(placed, key=lambda a: (a.span.line, a.span.column))


def attach(task: ast.Task, text: str, syntax: str = "task") -> Comments:
    """Ties the comments of ``text`` (the source of ``task``) to the anchors they precede; those above the
    task's name stay at the head of the file."""
    comments = Comments()
    ordered = anchors(task)
    name_line = _name_line(text, syntax)
    position = 0
    for line, comment in scan(text, syntax):
        while position < len(ordered) and ordered[position].span.line < line:
            position += 1
        if name_line is not None and line <= name_line:
            comments.head.append(comment)
        elif position == len(ordered):
            comments.end.append(comment)
        else:
            comments.above.setdefault(id(ordered[position]), []).append(comment)
    return comments


def _name_line(text: str, syntax: str) -> int | None:
    pattern = re.compile(r"task:" if syntax == "yaml" else r"\s*task\b")
    return next((n for n, line in enumerate(text.splitlines(), start=1) if pattern.match(line)), None)


#: the comments the printer running now writes (set by ``to_task`` and ``to_yaml`` of skilldsl.lang.format)
_NOTES: ContextVar[Comments | None] = ContextVar("comments", default=None)


@contextmanager
def writing(comments: Comments | None):
    """The comments to write while printing one task (none: an empty set)."""
    token = _NOTES.set(comments or Comments())
    try:
        yield _NOTES.get()
    finally:
        _NOTES.reset(token)


def being_written() -> Comments:
    """The comments of the task being printed now (an empty set outside a printer)."""
    return _NOTES.get() or Comments()


def yaml_comments(n: ast.Node) -> dict:
    """The placeholder entry of ``n``'s comments in the YAML being written (none outside it)."""
    return being_written().yaml_key(n)
