"""Files skilldsl writes: checked before any work starts, written atomically, never over an input.

    output = check_output("run.jsonl", inputs=[task.path])   # UserError now, not after the robot moved
    with AtomicFile(output) as handle:                       # a temporary file in the same folder...
        handle.write(b"...")                                 # ...renamed over the target on success

A reader of the target sees the old file or the complete new one, never a half-written one; an output that
is a symbolic link is replaced by a regular file (the file it points to is never written). ``os.devnull``
is the one non-regular file accepted (written directly): devices, FIFOs and sockets are refused, since
writing to them fails late (``/dev/full``) or blocks.
"""

from __future__ import annotations

import os
import stat
import tempfile
from collections.abc import Iterable
from pathlib import Path

from skilldsl.errors import UserError


def check_output(path, inputs: Iterable = (), make_parents: bool = False) -> Path:
    """``path`` as a Path once it is known to be writable and none of ``inputs``; UserError otherwise.

    ``make_parents`` creates a missing folder; otherwise a missing folder is an error.
    """
    path = Path(path)
    if _is_devnull(path):
        return path
    _refuse_inputs(path, inputs)
    info = _lstat(path)
    if info is not None and path.is_dir():
        raise UserError("output is a directory", str(path))
    if info is not None and not stat.S_ISLNK(info.st_mode) and not stat.S_ISREG(info.st_mode):
        raise UserError("output is not a regular file (a device, FIFO or socket)", str(path))
    folder = path.parent
    if make_parents:
        try:
            folder.mkdir(parents=True, exist_ok=True)
        except OSError as error:
            raise UserError(f"cannot create the output's folder: {error.strerror or error}", str(folder)) from None
    if not folder.is_dir():
        raise UserError("folder of the output does not exist", str(folder))
    try:
        probe = tempfile.NamedTemporaryFile(dir=folder, prefix=f".{path.name}.", delete=True)
    except OSError as error:
        raise UserError(f"cannot write here: {error.strerror or error}", str(path)) from None
    probe.close()
    return path


def write_atomic(path, data: bytes | str) -> None:
    """Replace ``path`` by ``data`` atomically (str is written as UTF-8)."""
    with AtomicFile(path) as handle:
        handle.write(data.encode("utf-8") if isinstance(data, str) else data)


class AtomicFile:
    """A binary file that appears at ``path`` complete when the ``with`` block ends without an exception;
    otherwise ``path`` is left untouched."""

    def __init__(self, path):
        self.path = Path(path)
        self.handle = None
        self.temporary: str | None = None

    def __enter__(self):
        if _is_devnull(self.path):
            self.handle = open(os.devnull, "wb")  # noqa: SIM115 - closed in __exit__
            return self.handle
        try:
            descriptor, self.temporary = tempfile.mkstemp(dir=self.path.parent, prefix=f".{self.path.name}.")
        except OSError as error:
            raise UserError(f"cannot write here: {error.strerror or error}", str(self.path)) from None
        os.fchmod(descriptor, 0o666 & ~_umask())
        self.handle = os.fdopen(descriptor, "wb")
        return self.handle

    def __exit__(self, kind, error, trace) -> None:
        try:
            self.handle.close()
        finally:
            if self.temporary is not None:
                if kind is None:
                    os.replace(self.temporary, self.path)
                else:
                    os.unlink(self.temporary)


def same_file(a, b) -> bool:
    """Whether paths ``a`` and ``b`` name the same file (through links, ``..`` and hard links)."""
    a, b = Path(a), Path(b)
    if os.path.realpath(a) == os.path.realpath(b):
        return True
    try:
        return os.path.samefile(a, b)
    except OSError:
        return False


def _refuse_inputs(path: Path, inputs: Iterable) -> None:
    for item in inputs:
        if item is not None and same_file(path, item):
            raise UserError(f"output is one of the inputs ({item}); refusing to overwrite it", str(path))


def _is_devnull(path: Path) -> bool:
    return os.path.realpath(path) == os.path.realpath(os.devnull)


def _lstat(path: Path) -> os.stat_result | None:
    try:
        return os.lstat(path)
    except FileNotFoundError:
        return None
    except OSError as error:
        raise UserError(f"cannot use as output: {error.strerror or error}", str(path)) from None


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask
