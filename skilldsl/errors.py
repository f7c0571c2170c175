"""Errors a user can cause. The CLI turns every :class:`UserError` into a message on stderr and exit code 2."""

from __future__ import annotations


class UserError(Exception):
    """Invalid input from a user: a task file, a demonstration, a model file or an argument.

    ``location`` is ``path``, ``path:line`` or ``path:line:col``; ``str(error)`` reads
    ``location: error: message`` like a compiler diagnostic.
    """

    def __init__(self, message: str, path: str | None = None, line: int | None = None, column: int | None = None):
        super().__init__(message)
        self.message = message
        self.path = path
        self.line = line
        self.column = column

    @property
    def location(self) -> str:
        parts = [str(p) for p in (self.path, self.line, self.column) if p is not None]
        return ":".join(parts)

    def __str__(self) -> str:
        return f"{self.location}: error: {self.message}" if self.location else f"error: {self.message}"


class DemoError(UserError):
    """A demonstration file that cannot be used."""


class ModelError(UserError):
    """A model file that is corrupted, foreign or of an unsupported format version.

    ``reason`` is what is wrong in a few words (``not a zip file``, ``member meta.json missing``), for
    messages that name the file themselves; it defaults to the message."""

    def __init__(self, message: str, path: str | None = None, reason: str | None = None):
        super().__init__(message, path)
        self.reason = reason or message


class SkillError(UserError):
    """A skill folder or skill.yaml that is missing or invalid."""


class Terminated(KeyboardInterrupt):
    """Not a user error: SIGTERM (``docker stop``, systemd, CI timeouts), raised by the handler the CLI
    installs. An interruption like Ctrl-C, so a running task is halted (the robot stops) and its trace
    completed the same way."""
