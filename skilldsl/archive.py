"""The model file format shared by encoders and the Broad Learning System: a zip of ``meta.json`` and one
``.npy`` per learned array. No pickle anywhere, so a model file from elsewhere cannot run code on load."""

from __future__ import annotations

import io
import json
import zipfile
from pathlib import Path

import numpy as np

from skilldsl.errors import ModelError
from skilldsl.outputs import write_atomic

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
    with zipfile.ZipFile(content, "w", compression=zipfile.ZIP_DEFLATED) as archive:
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
    ``what`` the file should have been.
    """
    path = Path(path)
    if not path.is_file():
        raise ModelError(f"{what} file not found", str(path))
    try:
        with zipfile.ZipFile(path) as archive:
            meta = json.loads(archive.read("meta.json"))
            arrays = {n[:-4]: np.load(io.BytesIO(archive.read(n)), allow_pickle=False)
                      for n in archive.namelist() if n.endswith(".npy")}
    except (zipfile.BadZipFile, KeyError, ValueError, OSError, EOFError) as exc:
        raise ModelError(f"not a skilldsl {what} file or corrupted ({exc})", str(path)) from None
    if not isinstance(meta, dict) or meta.get("format") != fmt:
        raise ModelError(f"not a skilldsl {what} file", str(path))
    if meta.get("format_version") != version:
        raise ModelError(f"{what} format version {meta.get('format_version')!r} is not supported "
                         f"(this skilldsl reads version {version}); retrain it", str(path))
    return meta, arrays
