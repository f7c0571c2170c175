"""Diagnostics as JSON records, the shape of ruff's ``--output-format json`` in skilldsl's terms.

One record per diagnostic::

    {"path": "tasks/pour.task", "line": 12, "column": 17, "end_line": 12, "end_column": 21,
     "severity": "error", "message": "unknown marker 'drnk'", "hint": "did you mean 'drink'?"}

Lines and columns are 1-based; the end is exclusive and equals the start when the parser knows no end.
``line`` and ``column`` are null for a problem of the whole file that has no position.
"""

from __future__ import annotations

from skilldsl.errors import UserError
from skilldsl.lang.errors import Diagnostic


def diagnostic_record(diagnostic: Diagnostic, path: str) -> dict:
    """The JSON record of one diagnostic of the file ``path`` (the span's own file when it has one)."""
    span = diagnostic.span
    record = {"path": span.path if span else path, "line": None, "column": None, "end_line": None,
              "end_column": None, "severity": diagnostic.severity, "message": diagnostic.message,
              "hint": diagnostic.hint}
    if span is not None:
        record.update(line=span.line, column=span.column, end_line=span.end_line or span.line,
                      end_column=span.end_column or span.column)
    return record


def user_error_record(error: UserError, path: str) -> dict:
    """The JSON record of a :class:`UserError` that is not a task diagnostic (e.g. an unreadable file)."""
    line, column = error.line, error.column or (1 if error.line else None)
    return {"path": error.path or path, "line": line, "column": column, "end_line": line, "end_column": column,
            "severity": "error", "message": error.message, "hint": None}
