"""The model file format shared by encoders and the Broad Learning System: a zip of ``meta.json`` and one
``.npy`` per learned array. No pickle anywhere, so a model file from elsewhere cannot run code on load.

An archive is built and read in memory with Ctrl-C and SIGTERM held back (milliseconds): an interruption
inside ``zipfile.ZipFile`` would leave an object that prints a traceback when it is collected."""

from __future__ import annotations

import io
import json
import zipfile
import zlib
from pathlib import Path

import numpy as np

from skilldsl.errors import ModelError
from skilldsl.files.inputs import problem, read_regular_file
from skilldsl.files.outputs import write_atomic
from skilldsl.interrupts import signals_deferred

#: the date of every member (the zip format's earliest): retraining on the same data gives the same file
FIXED_TIMESTAMP = (1980, 1, 1, 0, 0, 0)


def write_archive(path, meta: dict, arrays: dict[str, np.ndarray]) -> None:
    """Write ``meta`` (JSON-able) and ``arrays`` to ``path``, creating its folder.

    The file is replaced atomically (a link at ``path`` is replaced, never written through) and is the same
    byte for byte for the same content: its members carry a fixed timestamp.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    content = io.BytesIO()
    with signals_deferred(), zipfile.ZipFile(content, "w", compression=zipfile.ZIP_DEFLATED) as archive:
        _add_member(archive, "meta.json", json.dumps(meta, indent=1).encode())
        for key, value in arrays.items():
            buffer = io.BytesIO()
            np.save(buffer, np.asarray(value), allow_pickle=False)
            _add_member(archive, f"{key}.npy", buffer.getvalue())
    write_atomic(path, content.getvalue())


def _add_member(archive: zipfile.ZipFile, name: str, data: bytes) -> None:
    info = zipfile.ZipInfo(name, date_time=FIXED_TIMESTAMP)
    info.compress_type = zipfile.ZIP_DEFLATED
    info.external_attr = 0o644 << 16
    archive.writestr(info, data)


def read_archive(path, fmt: str, version: int, what: str = "model") -> tuple[dict, dict[str, np.ndarray]]:
    """(meta, arrays) of the archive at ``path``, checked to be of format ``fmt`` at ``version``.

    A missing, corrupted or foreign file, or another format version, raises :class:`ModelError` naming
    ``what`` the file should have been. Sizes are checked before anything is decompressed or allocated
    (a zip bomb or an ``.npy`` header claiming billions of values is refused); arrays must be numeric.
    """
    path = Path(path)
    try:
        content = read_regular_file(path, MAX_TOTAL_BYTES)
    except OSError as error:
        raise ModelError(problem(error, f"{what} file"), str(path)) from None
    try:
        with signals_deferred(), zipfile.ZipFile(io.BytesIO(content)) as archive:
            members = _checked_members(archive, path, what)
            meta = json.loads(_read_member(archive, members["meta.json"]))
            arrays = {name[:-4]: _load_array(archive, info, path)
                      for name, info in members.items() if name.endswith(".npy")}
    except (zipfile.BadZipFile, KeyError, ValueError, OSError, EOFError, RecursionError, zlib.error) as exc:
        reason = _damage(exc, content)
        raise ModelError(f"not a skilldsl {what} file or corrupted ({reason})", str(path), reason) from None
    if not isinstance(meta, dict) or meta.get("format") != fmt:
        raise ModelError(f"not a skilldsl {what} file", str(path))
    if meta.get("format_version") != version:
        raise ModelError(f"{what} format version {meta.get('format_version')!r} is not supported "
                         f"(this skilldsl reads version {version}); retrain it", str(path))
    return meta, arrays


def _damage(error: Exception, content: bytes) -> str:
    """What an exception of reading the archive ``content`` says about the file, in a few words."""
    if isinstance(error, zipfile.BadZipFile) and "not a zip file" in str(error):
        # a zip's directory is at its end: a file cut short begins like a zip and has none
        return "truncated zip file" if content.startswith(b"PK\x03\x04") else "not a zip file"
    if isinstance(error, KeyError):
        return f"member {error.args[0]} missing"
    if isinstance(error, (zipfile.BadZipFile, zlib.error, EOFError)):
        return f"truncated or damaged zip data: {error}"
    return str(error)


#: Largest member of an archive [bytes, uncompressed] and largest archive in total.
MAX_MEMBER_BYTES = 256 * 2**20
MAX_TOTAL_BYTES = 1024 * 2**20
MAX_MEMBERS = 1000


def _checked_members(archive: zipfile.ZipFile, path: Path, what: str) -> dict[str, zipfile.ZipInfo]:
    infos = archive.infolist()
    if len(infos) > MAX_MEMBERS:
        raise ModelError(f"{what} file has {len(infos)} members (at most {MAX_MEMBERS})", str(path))
    total = 0
    for info in infos:
        total += info.file_size
        if info.file_size > MAX_MEMBER_BYTES or total > MAX_TOTAL_BYTES:
            raise ModelError(f"{what} file member {info.filename} is too large ({info.file_size} bytes "
                             f"uncompressed; at most {MAX_MEMBER_BYTES} per member, {MAX_TOTAL_BYTES} in all)",
                             str(path))
    return {info.filename: info for info in infos}


def _read_member(archive: zipfile.ZipFile, info: zipfile.ZipInfo) -> bytes:
    return archive.read(info)  # stops at the size in the member's header (checked above), whatever the data


def _load_array(archive: zipfile.ZipFile, info: zipfile.ZipInfo, path: Path) -> np.ndarray:
    """The ``.npy`` member ``info``, after checking that its header's shape fits the member's size."""
    data = _read_member(archive, info)
    buffer = io.BytesIO(data)
    major, _ = np.lib.format.read_magic(buffer)
    read_header = np.lib.format.read_array_header_1_0 if major == 1 else np.lib.format.read_array_header_2_0
    shape, _, dtype = read_header(buffer, max_header_size=10_000)
    if dtype.kind not in "biuf" or dtype.hasobject:
        raise ModelError(f"array {info.filename} has data type {dtype}; a model holds numbers only", str(path))
    count = 1
    for size in shape:
        count *= size
    if count * dtype.itemsize != len(data) - buffer.tell():
        raise ModelError(f"array {info.filename}: its header claims shape {shape} of {dtype}, "
                         f"{count * dtype.itemsize} bytes, the member holds {len(data) - buffer.tell()}",
                         str(path))
    buffer.seek(0)
    return np.load(buffer, allow_pickle=False)
