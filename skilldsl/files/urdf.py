"""The files a URDF makes PyBullet open: the URDF itself and the meshes it names, checked before PyBullet sees
them (:func:`skilldsl.files.inputs.check_regular_file`: regular files of bounded size; a FIFO would block
PyBullet's loader, a link to ``/dev/zero`` exhaust its memory)."""

from __future__ import annotations

import xml.etree.ElementTree as ElementTree
from pathlib import Path

from skilldsl.files.inputs import check_regular_file, exists, read_regular_file

#: largest URDF read [bytes]
MAX_URDF_BYTES = 20_000_000
#: largest mesh file (.obj, .stl, .dae) a URDF or a scene names [bytes]
MAX_MESH_BYTES = 256 * 2**20


def named_files(urdf: str | Path) -> set[Path]:
    """The files a URDF names by a relative ``filename`` (meshes) that exist, found as PyBullet finds them:
    beside the URDF, ``package://`` stripped (also from the folder above, a ROS package's layout). Empty for
    a URDF that cannot be read or parsed (PyBullet's loader then says why)."""
    urdf = Path(urdf)
    try:
        root = ElementTree.fromstring(read_regular_file(urdf, MAX_URDF_BYTES))
    except (OSError, ElementTree.ParseError):
        return set()
    found = set()
    for name in {element.get("filename") for element in root.iter() if element.get("filename")}:
        packaged = name.startswith("package://")
        name = name.removeprefix("package://")
        if "://" in name or Path(name).is_absolute():
            continue
        folders = (urdf.parent, urdf.parent.parent) if packaged else (urdf.parent,)
        found |= {(folder / name).resolve() for folder in folders if exists(folder / name)}
    return found


def check_urdf(urdf: str | Path) -> None:
    """Raise :class:`~skilldsl.files.inputs.NotARegularFile` (or FileNotFoundError) unless the URDF and every
    file it names that exists are regular files within their bounds."""
    check_regular_file(urdf, MAX_URDF_BYTES)
    for mesh in sorted(named_files(urdf)):
        check_regular_file(mesh, MAX_MESH_BYTES)
