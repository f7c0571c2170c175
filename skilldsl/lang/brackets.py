"""Bracket matching before parsing: an unclosed ``(``, ``[`` or ``{`` is reported at the opener.

A parser only notices a missing closer where the text stops making sense (often at the end of the file);
the opener is where the user has to look. :func:`match_brackets` pairs brackets (strings and comments
skipped), reports each unclosed opener and each stray closer, and returns a repaired text (missing closers
inserted where they were found missing, stray closers blanked) so the parser can go on and find the other
syntax errors. The ``regions`` it returns (from an unclosed opener to its repair) are where parse errors are
consequences of the bracket error, not new ones.
"""

from __future__ import annotations

from dataclasses import dataclass, field

CLOSER = {"(": ")", "[": "]", "{": "}"}
OPENER = {v: k for k, v in CLOSER.items()}


@dataclass
class BracketReport:
    """Bracket errors ``(message, line, column)``, the repaired text, the regions
    ``((line, column), (line, column))`` that bracket errors leave in doubt, and ``too_deep``: the
    ``(line, column)`` of the first bracket opened deeper than the nesting limit (None within it)."""

    errors: list[tuple[str, int, int]] = field(default_factory=list)
    text: str = ""
    regions: list[tuple[tuple[int, int], tuple[int, int]]] = field(default_factory=list)
    too_deep: tuple[int, int] | None = None

    def in_doubt(self, line: int, column: int) -> bool:
        return any(start <= (line, column) <= end for start, end in self.regions)


def match_brackets(text: str, limit: int | None = None) -> BracketReport:
    """Pair the brackets of ``.task`` source ``text`` (see the module docstring); with ``limit``, stop at the
    first bracket opened deeper than ``limit`` (``too_deep``), before anything else is reported."""
    report = BracketReport()
    out: list[str] = []
    stack: list[tuple[str, int, int]] = []  # (opener, line, column)
    line, column, quote, comment, escaped = 1, 0, None, False, False
    for ch in text:
        column += 1
        if ch == "\n":
            line, column, comment = line + 1, 0, False
            quote = None  # strings do not span lines
        elif comment:
            pass
        elif quote:
            if escaped:
                escaped = False
            elif ch == "\\":
                escaped = True
            elif ch == quote:
                quote = None
        elif ch in "\"'":
            quote = ch
        elif ch == "#":
            comment = True
        elif ch in CLOSER:
            stack.append((ch, line, column))
            if limit is not None and len(stack) > limit:
                report.too_deep = (line, column)
                return report
        elif ch in OPENER:
            if any(opener == OPENER[ch] for opener, _, _ in stack):
                while stack[-1][0] != OPENER[ch]:
                    out.append(_unclosed(report, stack.pop(), (line, column)))
                stack.pop()
            else:
                report.errors.append((f"'{ch}' closes nothing", line, column))
                ch = " "
        out.append(ch)
    while stack:
        out.append(_unclosed(report, stack.pop(), (line, column + 1)))
    report.text = "".join(out)
    return report


def _unclosed(report: BracketReport, opened: tuple[str, int, int], at: tuple[int, int]) -> str:
    opener, line, column = opened
    report.errors.append((f"'{opener}' is never closed", line, column))
    report.regions.append(((line, column), (at[0], at[1] + 1_000)))  # closers inserted at ``at`` shift the line
    return CLOSER[opener]
