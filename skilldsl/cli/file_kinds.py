"""The kinds of file ``skilldsl check`` knows: how each is recognised and checked (one place to add a kind).

A :class:`FileKind` recognises its files (a ``.task`` file; a file named ``skill.yaml``; a YAML file whose
editor modeline names the kind's schema, ``# yaml-language-server: $schema=.../scene.schema.json``; else by its
top-level keys) and checks one against its own format, raising a located :class:`~skilldsl.errors.UserError`
(or a :class:`~skilldsl.lang.errors.TaskError` with every diagnostic of a task). :func:`register_file_kind`
adds a kind (a teaching file: its schema, its recogniser, its check); :func:`kind_of` says which kind a file
is, or why none fits.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from skilldsl.errors import UserError

#: what an editor's YAML language server reads, on a comment line of its own
_MODELINE = re.compile(r"^#\s*yaml-language-server:\s*\$schema=(\S+)", re.MULTILINE)
_SCHEMA_NAME = re.compile(r"([A-Za-z0-9_-]+)\.schema\.json$")


@dataclass(frozen=True)
class FileKind:
    """A kind of file: ``name``; ``schema`` (the name of its ``skilldsl/schema/*.schema.json``, None: none);
    ``recognise(path, keys)`` from the file's name and top-level keys (None: not a mapping); ``check(path,
    trusted)`` raises what is wrong (``trusted``: a task's ``import`` may run code)."""

    name: str
    schema: str | None
    recognise: Callable[[Path, set | None], bool]
    check: Callable[[Path, bool], None]


def _check_task(path: Path, trusted: bool) -> None:
    from skilldsl.lang.loader import load_task

    load_task(path, trusted=trusted)


def _check_scene(path: Path, trusted: bool) -> None:
    from skilldsl.scenes.file import load_scene_file

    load_scene_file(path)


def _check_robot(path: Path, trusted: bool) -> None:
    from skilldsl.sim.description import check_robot_file

    check_robot_file(path)


def _check_skill(path: Path, trusted: bool) -> None:
    from skilldsl.skills.settings import SkillSettings

    SkillSettings.load(path)


def _schema_keys(name: str) -> set[str]:
    from skilldsl.files.datafile import schema

    return set(schema(name).get("properties", {}))


#: every kind of file, in the order they are tried
FILE_KINDS: list[FileKind] = [
    FileKind("task", "task", lambda path, keys: path.suffix == ".task" or (keys is not None and "task" in keys),
             _check_task),
    FileKind("skill", None, lambda path, keys: path.name == "skill.yaml", _check_skill),
    FileKind("robot", "robot", lambda path, keys: keys is not None and "urdf" in keys, _check_robot),
    FileKind("scene", "scene", lambda path, keys: keys is not None and keys <= _schema_keys("scene"), _check_scene),
]


def register_file_kind(kind: FileKind, before: str | None = None) -> FileKind:
    """Make ``check`` know ``kind`` (tried before the kind named ``before``, else last); a kind of the same name
    is replaced."""
    FILE_KINDS[:] = [k for k in FILE_KINDS if k.name != kind.name]
    names = [k.name for k in FILE_KINDS]
    FILE_KINDS.insert(names.index(before) if before in names else len(FILE_KINDS), kind)
    return kind


def kind_of(path: str | Path) -> FileKind:
    """The kind of the file ``path``: its schema modeline's, else the first that recognises it; a
    :class:`UserError` naming the kinds when none does."""
    path = Path(path)
    if path.suffix == ".task":
        return FILE_KINDS[[k.name for k in FILE_KINDS].index("task")]
    text, keys = _head(path)
    named = _MODELINE.search(text)
    if named is not None:
        schema = _SCHEMA_NAME.search(named.group(1))
        kind = next((k for k in FILE_KINDS if schema and k.schema == schema.group(1)), None)
        if kind is not None:
            return kind
    for kind in FILE_KINDS:
        if kind.recognise(path, keys):
            return kind
    closest = _closest(keys)
    if closest is not None:     # most of a known kind's keys, one misspelt: its check says which
        return closest
    kinds = ", ".join(k.name for k in FILE_KINDS)
    raise UserError(f"not a kind of file skilldsl knows ({kinds}): a task file has 'task:', a robot file 'urdf:', "
                    "a skill file is named skill.yaml, and a first line '# yaml-language-server: "
                    "$schema=.../NAME.schema.json' says which", str(path), 1, 1)


def _closest(keys: set | None) -> FileKind | None:
    """The kind whose schema shares the most top-level keys with ``keys`` (None when none shares any)."""
    if not keys:
        return None
    shared = [(len(keys & _schema_keys(k.schema)), index) for index, k in enumerate(FILE_KINDS) if k.schema]
    count, index = max(shared, default=(0, 0))
    return FILE_KINDS[index] if count else None


def _head(path: Path) -> tuple[str, set | None]:
    """The file's text and its top-level keys (None when it is not a YAML mapping); the kind's own check
    reports what is wrong with a file that does not read."""
    import yaml

    from skilldsl.files.inputs import MAX_YAML_BYTES, NoAliasLoader, read_regular_file

    try:
        text = read_regular_file(path, MAX_YAML_BYTES).decode("utf-8-sig")
    except FileNotFoundError:
        raise UserError("file not found", str(path)) from None
    except (OSError, UnicodeDecodeError) as error:
        raise UserError(f"cannot read the file: {error}", str(path)) from None
    try:
        data = yaml.load(text, Loader=NoAliasLoader)
    except yaml.MarkedYAMLError as error:
        mark = error.problem_mark or error.context_mark
        line, column = (mark.line + 1, mark.column + 1) if mark is not None else (None, None)
        raise UserError(f"not valid YAML: {error.problem or error.context}", str(path), line, column) from None
    except yaml.YAMLError as error:
        raise UserError(f"not valid YAML: {error}", str(path)) from None
    if data is None:
        return text, set()
    return text, {str(k) for k in data} if isinstance(data, dict) else None
