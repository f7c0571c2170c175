"""Diagnostics of task files: every error with its span, collected and raised together as a TaskError.

A diagnostic renders like a compiler's::

    tasks/pour.task:12:17: error: unknown marker 'drnk'
        skill pick(goal = pose(drnk))
                               ^
      hint: did you mean 'drink'?
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable
from dataclasses import dataclass

from skilldsl.errors import UserError
from skilldsl.files.inputs import read_regular_file
from skilldsl.files.limits import MAX_TASK_BYTES
from skilldsl.lang.ast import Span

#: Most diagnostics reported for one task; later ones are summarised (protects against garbage input).
MAX_DIAGNOSTICS = 100


@dataclass(frozen=True)
class Diagnostic:
    """One problem in a task file: ``severity`` is ``error`` or ``warning``; ``hint`` an optional fix."""

    message: str
    span: Span | None = None
    severity: str = "error"
    hint: str | None = None

    @property
    def location(self) -> str:
        if self.span is None:
            return ""
        return f"{self.span.path}:{self.span.line}:{self.span.column}"

    def __str__(self) -> str:
        prefix = f"{self.location}: " if self.location else ""
        return f"{prefix}{self.severity}: {self.message}"

    def render(self, source: str | None = None) -> str:
        """The diagnostic, the offending source line and a caret under its column, then the hint."""
        lines = [str(self)]
        if self.span is not None and source is not None:
            text_lines = source.splitlines()
            if 1 <= self.span.line <= len(text_lines):
                text = "".join(c if c.isprintable() else " " if c == "\t" else "?"
                               for c in text_lines[self.span.line - 1])
                width = 1
                if self.span.end_line == self.span.line and self.span.end_column:
                    width = max(1, self.span.end_column - self.span.column)
                width = min(width, max(1, len(text) - self.span.column + 1))
                lines.append(f"    {text}")
                lines.append("    " + " " * (self.span.column - 1) + "^" + "~" * (width - 1))
        if self.hint:
            lines.append(f"  hint: {self.hint}")
        return "\n".join(lines)


class TaskError(UserError):
    """An invalid task file. ``diagnostics`` holds every problem found; ``render()`` prints them all."""

    def __init__(self, diagnostics: Iterable[Diagnostic], sources: dict[str, str] | None = None):
        self.diagnostics = list(diagnostics)
        self.sources = dict(sources or {})
        first = self.diagnostics[0] if self.diagnostics else Diagnostic("invalid task")
        span = first.span
        super().__init__(
            first.message,
            path=span.path if span else None,
            line=span.line if span else None,
            column=span.column if span else None,
        )

    def __str__(self) -> str:
        return "\n".join(str(d) for d in self.diagnostics)

    def render(self) -> str:
        """Every diagnostic with its source line and caret, and a count at the end."""
        parts = [d.render(self._source(d.span.path) if d.span else None) for d in self.diagnostics]
        errors = sum(d.severity == "error" for d in self.diagnostics)
        parts.append(f"{errors} error{'s' if errors != 1 else ''}")
        return "\n".join(parts)

    def _source(self, path: str) -> str | None:
        if path not in self.sources:
            try:
                text = read_regular_file(path, MAX_TASK_BYTES).decode("utf-8", errors="replace")
                self.sources[path] = None if "\0" in text else text
            except OSError:
                self.sources[path] = None
        return self.sources[path]


def did_you_mean(name: str, candidates: Iterable[str]) -> str | None:
    """A ``did you mean 'x'?`` hint for the candidate closest to ``name``, or None.

    Closest is the fewest edits (a typo: ``gmm`` -> ``gmr``, not ``tpgmm``), ties and longer names broken
    by difflib's similarity; a candidate more than a third of the name's length away only counts when
    difflib finds it close."""
    candidates = sorted(set(candidates))
    if not candidates:
        return None
    similarity = {c: difflib.SequenceMatcher(None, name, c).ratio() for c in candidates}
    best = min(candidates, key=lambda c: (edit_distance(name, c), -similarity[c]))
    if edit_distance(name, best) <= max(1, len(name) // 3):
        return f"did you mean '{best}'?"
    matches = difflib.get_close_matches(name, candidates, n=1, cutoff=0.6)
    return f"did you mean '{matches[0]}'?" if matches else None


def edit_distance(a: str, b: str) -> int:
    """Levenshtein distance (insertions, deletions, substitutions), with adjacent swaps counting one."""
    previous2: list[int] = []
    previous = list(range(len(b) + 1))
    for i, ca in enumerate(a, start=1):
        row = [i] + [0] * len(b)
        for j, cb in enumerate(b, start=1):
            row[j] = min(previous[j] + 1, row[j - 1] + 1, previous[j - 1] + (ca != cb))
            if i > 1 and j > 1 and ca == b[j - 2] and a[i - 2] == cb:
                row[j] = min(row[j], previous2[j - 2] + 1)
        previous2, previous = previous, row
    return previous[-1]


class Reporter:
    """Collects diagnostics while parsing and validating; :meth:`raise_if_errors` raises them together."""

    def __init__(self, sources: dict[str, str] | None = None):
        self.diagnostics: list[Diagnostic] = []
        self.sources: dict[str, str] = dict(sources or {})
        self._seen: set[tuple] = set()

    def error(self, message: str, span: Span | None = None, hint: str | None = None) -> None:
        key = (message, span)
        if key in self._seen:
            return
        self._seen.add(key)
        if len(self.diagnostics) < MAX_DIAGNOSTICS:
            self.diagnostics.append(Diagnostic(message, span, "error", hint))
        elif len(self.diagnostics) == MAX_DIAGNOSTICS:
            self.diagnostics.append(Diagnostic("too many errors; stopping here", span))

    def warning(self, message: str, span: Span | None = None, hint: str | None = None) -> None:
        """A problem that does not stop the file from loading (shown, never raised)."""
        if (message, span) not in self._seen and len(self.diagnostics) < MAX_DIAGNOSTICS:
            self._seen.add((message, span))
            self.diagnostics.append(Diagnostic(message, span, "warning", hint))

    def unknown(self, what: str, name: str, span: Span | None, candidates: Iterable[str]) -> None:
        """``unknown <what> '<name>'`` with a did-you-mean hint, or the list of valid names if short."""
        candidates = sorted(set(candidates))
        hint = did_you_mean(name, candidates)
        if hint is None and candidates and len(candidates) <= 8:
            hint = "expected one of: " + ", ".join(candidates)
        noun, _, owner = what.partition(" of ")
        self.error(f"unknown {noun} '{name}'" + (f" of {owner}" if owner else ""), span, hint)

    def reported_within(self, span: Span | None) -> bool:
        """Whether an error was reported inside ``span`` already (a node whose own problem is known gets no
        cascading "has no child" or "unknown command" on top)."""
        if span is None:
            return False
        end = (span.end_line or span.line, span.end_column or span.column)
        return any(d.span is not None and d.span.path == span.path
                   and (span.line, span.column) <= (d.span.line, d.span.column) <= end
                   for d in self.diagnostics if d.severity == "error")

    @property
    def has_errors(self) -> bool:
        return any(d.severity == "error" for d in self.diagnostics)

    def raise_if_errors(self) -> None:
        if self.has_errors:
            ordered = sorted(self.diagnostics, key=_order)
            raise TaskError(ordered, self.sources)


def _order(d: Diagnostic):
    s = d.span
    return (s is None, s.path if s else "", s.line if s else 0, s.column if s else 0)
