"""What the command line writes to a terminal: diagnostics through ``logging``, colour on a terminal only.

Results (``path: ok``, the tables, the JSON) are printed to stdout by the commands; what a command says
about its own work (a model trained on first use, where a trace went) goes to the ``skilldsl`` logger,
shown on stderr: ``-q`` keeps only warnings and errors, ``-qq`` only errors, ``-v`` adds debug detail.
Colour is used only when the stream is a terminal and ``NO_COLOR`` is unset (https://no-color.org);
``FORCE_COLOR`` turns it on elsewhere (e.g. under a pager that understands it).
"""

from __future__ import annotations

import logging
import os
import re
import sys

LOGGER = "skilldsl"

_CODES = {"red": "31", "green": "32", "yellow": "33", "cyan": "36", "bold": "1", "bold red": "1;31",
          "bold yellow": "1;33"}
#: Colour of each node status printed by ``run``.
STATUS_STYLES = {"SUCCESS": "green", "FAILURE": "bold red", "RUNNING": "yellow", "INVALID": "yellow",
                 "SKIPPED": "cyan"}
_SEVERITY = re.compile(r"(?m)^(?P<location>\S[^\n]*?: )?(?P<severity>error|warning)(?P<colon>:)")
_SEVERITY_STYLES = {"error": "bold red", "warning": "bold yellow"}


def colour_enabled(stream) -> bool:
    """Whether to colour text written to ``stream``."""
    if os.environ.get("NO_COLOR"):
        return False
    if os.environ.get("FORCE_COLOR"):
        return True
    isatty = getattr(stream, "isatty", None)
    return bool(isatty and isatty()) and os.environ.get("TERM") != "dumb"


def paint(text: str, style: str, stream) -> str:
    """``text`` in ``style`` (a key of the colour table) when ``stream`` gets colour, else unchanged."""
    if not text or not colour_enabled(stream):
        return text
    return f"\033[{_CODES[style]}m{text}\033[0m"


def paint_status(status: str, stream, width: int = 0) -> str:
    """A node status (SUCCESS, FAILURE, ...) padded to ``width``, coloured by :data:`STATUS_STYLES`."""
    padded = f"{status:<{width}}"
    style = STATUS_STYLES.get(status)
    return paint(padded, style, stream) if style else padded


def print_warnings(reporter) -> None:
    """The warnings a :class:`skilldsl.lang.errors.Reporter` collected while a task loaded, on stderr."""
    for diagnostic in reporter.diagnostics:
        if diagnostic.severity == "warning":
            source = reporter.sources.get(diagnostic.span.path) if diagnostic.span is not None else None
            print(paint_diagnostics(diagnostic.render(source), sys.stderr), file=sys.stderr)


def paint_diagnostics(text: str, stream) -> str:
    """Compiler-style diagnostics with the location in bold and ``error``/``warning`` coloured."""
    if not colour_enabled(stream):
        return text

    def colour(match: re.Match) -> str:
        location = match.group("location") or ""
        severity = match.group("severity")
        return paint(location, "bold", stream) + paint(severity, _SEVERITY_STYLES[severity], stream) + ":"

    return _SEVERITY.sub(colour, text)


class _StderrHandler(logging.Handler):
    """Writes to the current ``sys.stderr`` (which tests and redirections may have replaced)."""

    def emit(self, record: logging.LogRecord) -> None:
        try:
            message = self.format(record)
            if record.levelno >= logging.WARNING:
                severity = "error" if record.levelno >= logging.ERROR else "warning"
                message = paint_diagnostics(f"skilldsl: {severity}: {message}", sys.stderr)
            sys.stderr.write(message + "\n")
            sys.stderr.flush()
        except Exception:  # noqa: BLE001 - logging must never raise (logging.Handler convention)
            self.handleError(record)


def configure_logging(verbosity: int) -> logging.Logger:
    """The ``skilldsl`` logger at ``verbosity`` (``-v`` count minus ``-q`` count), writing to stderr."""
    levels = {-2: logging.ERROR, -1: logging.WARNING, 0: logging.INFO, 1: logging.DEBUG}
    logger = logging.getLogger(LOGGER)
    logger.setLevel(levels[max(-2, min(1, verbosity))])
    for handler in [h for h in logger.handlers if isinstance(h, _StderrHandler)]:
        logger.removeHandler(handler)
    handler = _StderrHandler()
    handler.setFormatter(logging.Formatter("%(message)s"))
    logger.addHandler(handler)
    logger.propagate = False
    return logger
