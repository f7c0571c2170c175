"""The model file format shared by encoders and the Broad Learning System: a zip of ``meta.json`` and one
``.npy`` per learned array. No pickle anywhere, so a model file from elsewhere cannot run code on load."""

from __future__ import annotations

import io
import json
import zipfile
from pathlib import Path

import numpy as np

from skilldsl.errors import ModelError


def write_archive(path, meta: dict, arrays: dict[str, np.ndarray]) -> None:
    """Write ``meta`` (JSON-able) and ``arrays`` to ``path``, creating its folder."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with zipfile.ZipFile(path, "w", compression=zipfile.ZIP_DEFLATED) as archive:
        archive.writestr("meta.json", json.dumps(meta, indent=1))
        for key, value in arrays.items():
            buffer = io.BytesIO()
            np.save(buffer, np.asarray(value), allow_pickle=False)
            archive.writestr(f"{key}.npy", buffer.getvalue())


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
