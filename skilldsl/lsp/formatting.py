"""Formatting a document the way ``skilldsl fmt`` prints it, in the document's own syntax.

``fmt`` prints the AST with the document's comments (:mod:`skilldsl.lang.comments`), so nothing written in it
is lost.
"""

from __future__ import annotations

from skilldsl.lang.comments import attach
from skilldsl.lang.errors import Reporter
from skilldsl.lang.format import to_task, to_yaml
from skilldsl.lang.loader import parse_text, syntax_of
from skilldsl.lsp.analysis import Analysis


def formatted(analysis: Analysis) -> tuple[str | None, str]:
    """(the formatted text, "") or (None, why the document is left unformatted)."""
    reporter = Reporter()
    task = parse_text(analysis.text, str(analysis.path), reporter)
    if task is None or reporter.has_errors:
        return None, "not formatted: the file does not parse (see its diagnostics)"
    syntax = syntax_of(analysis.path) or "task"
    comments = attach(task, analysis.text, syntax)
    return (to_yaml(task, comments) if syntax == "yaml" else to_task(task, comments)), ""

