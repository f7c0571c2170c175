"""The files a URDF makes PyBullet open: the URDF itself, the meshes it names and the material and texture files
those name (an OBJ's ``mtllib``, an MTL's ``map_Kd``), checked before PyBullet sees them
(:func:`skilldsl.files.inputs.read_regular_file`: regular files of bounded size; a FIFO would block PyBullet's
loader, a link to ``/dev/zero`` exhaust its memory)."""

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
    """Raise :class:`~skilldsl.files.inputs.NotARegularFile` (or FileNotFoundError) unless the URDF, every file it
    names that exists and the files those name are regular files within their bounds."""
    check_regular_file(urdf, MAX_URDF_BYTES)
    for mesh in sorted(named_files(urdf)):
        check_mesh(mesh)


#: the lines of OBJ and MTL files that name another file PyBullet's loaders open
_NAMING = (b"mtllib", b"map_Ka", b"map_Kd", b"map_Ks", b"map_Ns", b"map_d", b"map_bump", b"bump", b"norm")


def check_mesh(mesh: str | Path) -> None:
    """Raise as :func:`check_urdf` unless the mesh file and the material and texture files it names (an OBJ's
    ``mtllib``, an MTL's ``map_*``, beside it) that exist are regular files within their bounds."""
    mesh = Path(mesh)
    data = read_regular_file(mesh, MAX_MESH_BYTES)
    if mesh.suffix.lower() not in (".obj", ".mtl"):
        return
    for line in data.splitlines():
        words = line.split()
        if len(words) >= 2 and words[0] in _NAMING:
            named = mesh.parent / words[-1].decode("utf-8", errors="replace")
            if not exists(named):
                continue   # PyBullet draws the mesh without it
            if mesh.suffix.lower() == ".obj" and named.suffix.lower() == ".mtl":
                check_mesh(named)   # one level: an MTL's own names are checked, never followed further
            else:
                check_regular_file(named, MAX_MESH_BYTES)
