"""Reading files a user names: regular files only, of bounded size, read in one go.

A FIFO or a device named as a demonstration, task or scene would block or never end; a directory where a
file is expected would end in a traceback. :func:`read_regular_file` refuses them with an OSError whose
message says what the path is, which each loader turns into its own ``path: error: ...`` diagnostic.
"""

from __future__ import annotations

import os
import stat
from pathlib import Path

import yaml

from skilldsl.files.limits import MAX_INTEGER_DIGITS

#: largest YAML settings file read (scenes, robots, skills) [bytes]
MAX_YAML_BYTES = 1_000_000


class NotARegularFile(OSError):
    """A path that exists but is a directory, FIFO, socket or device, or a file larger than allowed."""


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


def read_regular_file(path, max_bytes: int) -> bytes:
    """The bytes of the regular file ``path`` (FileNotFoundError when missing, NotARegularFile when it is
    not a regular file or larger than ``max_bytes``)."""
    path = Path(path)
    mode = os.stat(path).st_mode
    if stat.S_ISDIR(mode):
        raise NotARegularFile(f"{path} is a directory, not a file")
    if not stat.S_ISREG(mode):
        raise NotARegularFile(f"{path} is not a regular file (a FIFO, socket or device)")
    with open(path, "rb") as handle:
        # read(n) allocates n bytes first: ask for the file's size (plus one, to see it grow), not the bound
        budget = min(os.fstat(handle.fileno()).st_size, max_bytes) + 1
        data = handle.read(budget)
        if len(data) == budget and budget <= max_bytes:   # it grew since: read on, within the bound
            data += handle.read(max_bytes + 1 - budget)
    if len(data) > max_bytes:
        raise NotARegularFile(f"{path} is larger than {max_bytes} bytes")
    return data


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
