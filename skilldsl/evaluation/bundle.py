"""The files a campaign's episodes read, packed for workers that do not share this machine's file system.

A spec names files by path: a task file, a skill folder, a data file. :meth:`FileBundle.of_specs` finds every
such path in the specs (any string that looks like a path and names a file or a skill folder), adds what each
task file reads -- its includes, skill folders (with their trained models) and data sets -- and what each
robot file reads -- its URDF beside it and the URDF's meshes -- and packs them into one zip, keeping their
places relative to one another (a task's ``"../skills/pick"`` still leads to the skill). A worker unpacks the
bundle once into a cache folder named by its digest (:func:`unpack`); :meth:`FileBundle.localise` points a
spec's paths into that folder, and :meth:`FileBundle.restore` turns the paths in the outcome back into the
names the spec used, so an outcome reads the same wherever the episode ran.

Python modules a task imports are not files of the bundle: every worker has skilldsl and the task's
``import`` modules installed.
"""

from __future__ import annotations

import hashlib
import io
import os
import shutil
import tempfile
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from skilldsl.errors import UserError
from skilldsl.files.inputs import problem, read_regular_file

#: folders never packed (caches)
SKIPPED_FOLDERS = {"__pycache__", ".git", ".pytest_cache"}
#: largest file of a bundle [bytes] (the bundle travels through Ray's object store)
MAX_FILE_BYTES = 256 * 2**20


@dataclass(frozen=True)
class FileBundle:
    """``data``: the zip; ``digest``: its SHA-256; ``names``: each path string of the specs -> its place in
    the bundle (a relative POSIX path); ``root``: the folder of this machine the places are relative to."""

    data: bytes
    digest: str
    names: dict[str, str] = field(default_factory=dict)
    root: str = ""

    @classmethod
    def of_specs(cls, specs: list[dict[str, Any]]) -> FileBundle:
        """The bundle of every file the specs name (see the module docstring)."""
        from skilldsl.sim.description import files_read  # what a robot file (--arm FILE) reads

        named = {text: Path(text).resolve() for spec in specs for text in _strings(spec) if _names_a_path(text)}
        paths = set(named.values())
        for path in list(paths):
            if path.is_file():
                paths.update(_task_dependencies(path) | files_read(path))
        if not paths:
            return cls(b"", "", {}, "")
        root = Path(os.path.commonpath([str(p) for p in paths]))
        if root in paths and root.is_file():
            root = root.parent
        files = sorted({f for p in paths for f in _files(p)})
        data = _zip(files, root)
        names = {text: path.relative_to(root).as_posix() or "." for text, path in named.items()}
        return cls(data, hashlib.sha256(data).hexdigest(), names, str(root))

    def localise(self, spec: Any, folder: Path) -> Any:
        """``spec`` with each path string it names pointing into ``folder`` (where the bundle is unpacked)."""
        return _replace(spec, {text: str(folder / place) for text, place in self.names.items()})

    def restore(self, outcome: Any, folder: Path) -> Any:
        """``outcome`` with the paths into ``folder`` named as on this machine: the spec's own strings where
        they were exactly those, the same files under :attr:`root` elsewhere (inside messages)."""
        exact = {str(folder / place): text for text, place in self.names.items()}
        return _replace(outcome, exact, (str(folder), self.root))


_UNPACKED: dict[str, Path] = {}


def unpack(data: bytes, digest: str, cache: str | Path | None = None) -> Path:
    """The folder where bundle ``digest`` is unpacked on this machine, unpacking it once per machine (the
    cache folder is shared by the workers of a node; the first to finish moves its copy into place)."""
    if digest in _UNPACKED:
        return _UNPACKED[digest]
    cache = Path(cache or Path(tempfile.gettempdir()) / "skilldsl-bundles")
    folder = cache / digest
    if not folder.is_dir():
        cache.mkdir(parents=True, exist_ok=True)
        staging = Path(tempfile.mkdtemp(prefix=f".{digest[:12]}-", dir=cache))
        with zipfile.ZipFile(io.BytesIO(data)) as archive:
            archive.extractall(staging)
        try:
            staging.rename(folder)
        except OSError:            # another worker of this node was first
            shutil.rmtree(staging, ignore_errors=True)
    _UNPACKED[digest] = folder
    return folder


def _strings(value: Any):
    if isinstance(value, str):
        yield value
    elif isinstance(value, dict):
        for item in value.values():
            yield from _strings(item)
    elif isinstance(value, (list, tuple)):
        for item in value:
            yield from _strings(item)


def _names_a_path(text: str) -> bool:
    """A string is taken for a path when it looks like one (a separator or a file suffix) and names a file or
    a skill folder (never any other folder: ``"/"`` is no request to ship the disk)."""
    from skilldsl.skills.settings import SKILL_FILE

    if len(text) >= 4096 or not (os.sep in text or "/" in text or Path(text).suffix):
        return False
    return os.path.isfile(text) or os.path.isfile(os.path.join(text, SKILL_FILE))


def _task_dependencies(path: Path) -> set[Path]:
    """What the task file ``path`` reads: included files (recursively), skill folders, policy data sets; an
    empty set for a file that is no task file."""
    from skilldsl.lang.loader import parse_file, syntax_of

    if syntax_of(path) is None:
        return set()
    try:
        task = parse_file(path)
    except UserError:
        return set()
    base = path.parent
    found = {Path(os.path.normpath(base / skill.path)) for skill in task.skills}
    found |= {Path(os.path.normpath(base / policy.data)) for policy in task.policies if policy.data}
    for include in task.includes:
        included = Path(os.path.normpath(base / include.path))
        if included.is_file() and included not in found:
            found |= {included} | _task_dependencies(included)
    return {p for p in found if p.exists()}


def _files(path: Path):
    if path.is_file():
        yield path
        return
    for folder, subfolders, names in os.walk(path):
        subfolders[:] = sorted(s for s in subfolders if s not in SKIPPED_FOLDERS)
        for name in sorted(names):
            yield Path(folder) / name


def _zip(files: list[Path], root: Path) -> bytes:
    """The zip of ``files`` under their paths relative to ``root``, byte for byte the same for the same files
    (fixed timestamps), so its digest names its content."""
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", compression=zipfile.ZIP_DEFLATED, compresslevel=1) as archive:
        for path in files:
            info = zipfile.ZipInfo(path.relative_to(root).as_posix(), date_time=(1980, 1, 1, 0, 0, 0))
            info.compress_type = zipfile.ZIP_DEFLATED
            archive.writestr(info, _read(path))
    return buffer.getvalue()


def _read(path: Path) -> bytes:
    try:
        return read_regular_file(path, MAX_FILE_BYTES)
    except OSError as error:
        raise UserError(problem(error, "file for the cluster's workers"), str(path)) from None


def _replace(value: Any, exact: dict[str, str], prefix: tuple[str, str] | None = None) -> Any:
    if isinstance(value, str):
        if value in exact:
            return exact[value]
        return value.replace(*prefix) if prefix and prefix[0] in value else value
    if isinstance(value, dict):
        return {key: _replace(item, exact, prefix) for key, item in value.items()}
    if isinstance(value, list):
        return [_replace(item, exact, prefix) for item in value]
    if isinstance(value, tuple):
        return tuple(_replace(item, exact, prefix) for item in value)
    return value
