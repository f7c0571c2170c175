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

#: largest YAML settings file read (scenes, robots, skills) [bytes]
MAX_YAML_BYTES = 1_000_000


class NotARegularFile(OSError):
    """A path that exists but is a directory, FIFO, socket or device, or a file larger than allowed."""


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
        data = handle.read(max_bytes + 1)
    if len(data) > max_bytes:
        raise NotARegularFile(f"{path} is larger than {max_bytes} bytes")
    return data


class NoAliasLoader(yaml.SafeLoader):
    """YAML's safe loader refusing aliases (``*name``): they buy nothing in settings files and make "billion
    laughs" documents that expand to gigabytes."""

    def compose_node(self, parent, index):
        if self.check_event(yaml.events.AliasEvent):
            raise yaml.composer.ComposerError(None, None, "YAML anchors and aliases are not supported here",
                                              self.peek_event().start_mark)
        return super().compose_node(parent, index)


def load_yaml_file(path, loader: type[yaml.SafeLoader] = NoAliasLoader):
    """The YAML document in the regular file ``path`` (OSError, UnicodeDecodeError or yaml.YAMLError)."""
    return yaml.load(read_regular_file(path, MAX_YAML_BYTES).decode("utf-8-sig"), Loader=loader)
