"""Reading files a user names: regular files only, bounded by what is read, through one reader.

Every file skilldsl reads on a user's behalf (task files and their includes, skill.yaml, demonstrations,
models, scene and robot files, the URDFs and meshes they name, BLS data, traces and recordings) goes through
:func:`read_regular_file`, or through :func:`check_regular_file` when another library (PyBullet) opens it, or
:func:`require_regular_file` when one streams it (a video):

- a directory, FIFO, socket or device - also behind a symbolic link - is refused with
  :class:`NotARegularFile`, whose message says what the path is; each loader turns it into its own
  ``path: error: ...`` diagnostic. A FIFO is opened without blocking (``O_NONBLOCK``) and recognised by
  ``fstat`` on the open descriptor, so a file swapped for one after a check is caught too;
- the size is bounded by what is read (at most ``max_bytes + 1`` bytes, in chunks), never by what ``stat``
  says: a link to ``/dev/zero`` or a file that grows while it is read cannot exhaust memory.
"""

from __future__ import annotations

import errno
import os
import stat
from pathlib import Path

import yaml

from skilldsl.files.limits import MAX_INTEGER_DIGITS

#: largest YAML settings file read (scenes, robots, skills) [bytes]
MAX_YAML_BYTES = 1_000_000
#: read size of one chunk [bytes]: a bound of gigabytes is never allocated up front
_CHUNK = 1 << 20
_OPEN_FLAGS = os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_NOCTTY", 0) | getattr(os, "O_CLOEXEC", 0)


class NotARegularFile(OSError):
    """A path that exists but is a directory, FIFO, socket or device, or a file larger than allowed.

    ``filename`` is the path, ``reason`` the message without it (``is a FIFO, not a regular file``);
    ``str()`` is both (``demos/x.csv is a FIFO, not a regular file``)."""

    def __init__(self, path, reason: str):
        super().__init__(errno.EINVAL, reason, str(path))
        self.reason = reason

    def __str__(self) -> str:
        return f"{self.filename} {self.reason}"


def is_dir(path) -> bool:
    """Whether ``path`` is a directory; False, not an exception, for a name the OS cannot even look up
    (too long, a component that is a file), which ``Path.is_dir`` raises for on Python 3.11."""
    try:
        return stat.S_ISDIR(os.stat(path).st_mode)
    except (OSError, ValueError):
        return False


def is_file(path) -> bool:
    """Whether ``path`` is a regular file (False for any name the OS cannot look up; see :func:`is_dir`)."""
    try:
        return stat.S_ISREG(os.stat(path).st_mode)
    except (OSError, ValueError):
        return False


def exists(path) -> bool:
    """Whether anything is at ``path`` (a broken link counts; False for a name the OS cannot look up)."""
    try:
        os.lstat(path)
    except (OSError, ValueError):
        return False
    return True


def _kind(mode: int) -> str | None:
    """What a file of ``mode`` is, when it is not a regular file."""
    if stat.S_ISREG(mode):
        return None
    if stat.S_ISDIR(mode):
        return "is a directory, not a file"
    kinds = ((stat.S_ISFIFO, "a FIFO (named pipe)"), (stat.S_ISSOCK, "a socket"),
             (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"))
    what = next((name for test, name in kinds if test(mode)), "not a file")
    return f"is {what}, not a regular file"


def _open_regular(path: Path) -> int:
    """A descriptor of the regular file ``path`` (FileNotFoundError, NotARegularFile, or the OS's error).

    ``stat`` first, so that a device is not even opened in the ordinary case; then ``fstat`` of what was
    opened, without blocking, so that a FIFO put there in between is refused too."""
    kind = _kind(os.stat(path).st_mode)
    if kind is not None:
        raise NotARegularFile(path, kind)
    try:
        descriptor = os.open(path, _OPEN_FLAGS)
    except OSError as error:   # a socket cannot be opened (ENXIO); a FIFO without a writer opens at once
        if error.errno in (errno.ENXIO, errno.EOPNOTSUPP):
            raise NotARegularFile(path, _kind(os.stat(path).st_mode) or "cannot be opened") from None
        raise
    kind = _kind(os.fstat(descriptor).st_mode)
    if kind is not None:
        os.close(descriptor)
        raise NotARegularFile(path, kind)
    return descriptor


def read_regular_file(path, max_bytes: int) -> bytes:
    """The bytes of the regular file ``path``, at most ``max_bytes`` of them.

    Raises FileNotFoundError when it is missing, :class:`NotARegularFile` when it is not a regular file (a
    link is followed) or holds more than ``max_bytes`` (found by reading ``max_bytes + 1``), and the OS's
    OSError otherwise (permissions, a name too long)."""
    path = Path(path)
    descriptor = _open_regular(path)
    chunks, size = [], 0
    try:
        while size <= max_bytes:
            chunk = os.read(descriptor, min(_CHUNK, max_bytes + 1 - size))
            if not chunk:
                break
            chunks.append(chunk)
            size += len(chunk)
    finally:
        os.close(descriptor)
    if size > max_bytes:
        raise NotARegularFile(path, f"is larger than {max_bytes} bytes")
    return b"".join(chunks)


def read_text_file(path, max_bytes: int) -> str:
    """The UTF-8 text (a BOM dropped) of the regular file ``path``: :func:`read_regular_file`, decoded
    (UnicodeDecodeError for other bytes)."""
    return read_regular_file(path, max_bytes).decode("utf-8-sig")


def require_regular_file(path) -> Path:
    """``path``, once it is known to be a regular file (opened without blocking and checked by ``fstat``, not
    read), for a library that streams it itself (OpenCV's video reader); raises as :func:`read_regular_file`."""
    os.close(_open_regular(Path(path)))
    return Path(path)


def check_regular_file(path, max_bytes: int) -> Path:
    """``path``, once it is known to be a regular file of at most ``max_bytes`` (read through, as
    :func:`read_regular_file` does), for a library that opens it itself (PyBullet's URDF and mesh loaders).
    Raises as :func:`read_regular_file` does."""
    read_regular_file(path, max_bytes)
    return Path(path)


def problem(error: OSError, what: str = "file") -> str:
    """The message about ``what`` (``"demonstration file"``) that ``error`` of the reader means, without the
    path (each caller locates it): ``demonstration file is a FIFO (named pipe), not a regular file``,
    ``... not found``, ``... cannot be read: Permission denied``."""
    if isinstance(error, NotARegularFile):
        return f"{what} {error.reason}"
    if isinstance(error, FileNotFoundError):
        return f"{what} not found"
    return f"{what} cannot be read: {error.strerror or error}"


class NoAliasLoader(yaml.SafeLoader):
    """YAML's safe loader refusing aliases (``*name``): they buy nothing in settings files and make "billion
    laughs" documents that expand to gigabytes; and integers longer than MAX_INTEGER_DIGITS."""

    def compose_node(self, parent, index):
        if self.check_event(yaml.events.AliasEvent):
            raise yaml.composer.ComposerError(None, None, "YAML anchors and aliases are not supported here",
                                              self.peek_event().start_mark)
        return super().compose_node(parent, index)

    def construct_yaml_int(self, node):
        digits = len(node.value.replace("_", "").lstrip("+-"))
        if digits > MAX_INTEGER_DIGITS:
            raise yaml.constructor.ConstructorError(None, None, f"integer of {digits} digits (at most "
                                                    f"{MAX_INTEGER_DIGITS})", node.start_mark)
        return super().construct_yaml_int(node)


NoAliasLoader.add_constructor("tag:yaml.org,2002:int", NoAliasLoader.construct_yaml_int)


def load_yaml_file(path, loader: type[yaml.SafeLoader] = NoAliasLoader):
    """The YAML document in the regular file ``path`` (OSError, UnicodeDecodeError or yaml.YAMLError)."""
    return yaml.load(read_regular_file(path, MAX_YAML_BYTES).decode("utf-8-sig"), Loader=loader)
