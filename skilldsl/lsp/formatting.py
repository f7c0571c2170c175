"""Formatting a document the way ``skilldsl fmt`` prints it, in the document's own syntax.

``fmt`` prints the AST, which keeps no comments: a document with comments is left as it is (with the
reason), never stripped of them.
"""

from __future__ import annotations

from skilldsl.lang.errors import Reporter
from skilldsl.lang.format import to_task, to_yaml
from skilldsl.lang.loader import parse_text, syntax_of
from skilldsl.lsp.analysis import Analysis


def formatted(analysis: Analysis) -> tuple[str | None, str]:
    """(the formatted text, "") or (None, why the document is left unformatted)."""
    if has_comments(analysis.text):
        return None, "not formatted: skilldsl fmt does not keep comments, and this file has some"
    reporter = Reporter()
    task = parse_text(analysis.text, str(analysis.path), reporter)
    if task is None or reporter.has_errors:
        return None, "not formatted: the file does not parse (see its diagnostics)"
    return (to_yaml(task) if syntax_of(analysis.path) == "yaml" else to_task(task)), ""


def has_comments(text: str) -> bool:
    """Whether ``text`` has a ``#`` comment: a ``#`` outside quotes, at the start of a line or after a blank
    (YAML's rule; in .task files a ``#`` can only start a comment)."""
    for line in text.splitlines():
        quote = None
        for index, char in enumerate(line):
            if quote:
                if char == quote and line[index - 1] != "\\":
                    quote = None
            elif char in "\"'":
                quote = char
            elif char == "#" and (index == 0 or line[index - 1].isspace()):
                return True
    return False
