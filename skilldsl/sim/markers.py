"""ArUco tags in the PyBullet world: textures, textured quads, and their ground-truth poses.

A tag is a thin visual-only quad (no collision shape, no mass) textured with a ``cv2.aruco`` marker image.

Dictionary and size
-------------------
The comparative study (xArm6, wrist RealSense, ArUco tags) does not state its dictionary; the issue asks for
6x6 bits and 30 mm. We use ``DICT_6X6_50``: 6x6 bits as asked, and the smallest 6x6 dictionary, because
a dictionary with fewer codes has a larger minimum Hamming distance between codes, so fewer false
identifications, and a cell of 50 ids is plenty. ``size_m`` is the side of the black square (the 8x8
cells: 6x6 data bits plus the 1-cell black border), 30 mm by default, as a printed tag is measured. The
texture adds a white quiet zone of ``QUIET_ZONE_CELLS`` cells around it (a detector needs a light margin to
find the black square), so the visible quad is ``size_m * (8 + 2 * QUIET_ZONE_CELLS) / 8`` wide.

Marker frame
------------
OpenCV's convention: origin at the centre of the tag, x to the right and y up as the image is read, z out of
the printed face (towards a camera that sees it). The corners, in the order ``cv2.aruco`` reports them, are
(-s/2, s/2), (s/2, s/2), (s/2, -s/2), (-s/2, -s/2).

Attachment
----------
:func:`attach_marker` puts a quad on an existing body at a ``local_pose`` relative to the body's base frame as
PyBullet reports it (:func:`pybullet.getBasePositionAndOrientation`, i.e. the base inertial frame) or to a
link frame (``worldLinkFramePosition``). The quad is its own visual-only body; it has no physical effect and
follows its parent when :func:`sync_markers` is called, which :class:`skilldsl.sim.camera.WristCamera` does
before every image for the markers it was given (and a GUI loop may do each step). Fixed table spots use
:func:`add_fixed_marker`.

Ground truth
------------
:func:`marker_pose_ground_truth` reads the simulator state. It exists for SCORING and tests only: control
code (goal expressions, skill leaves) must never call it; goals come from :mod:`skilldsl.perception`.
"""

from __future__ import annotations

import os
import tempfile
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import cv2
import numpy as np
import pybullet as p

from skilldsl.geometry import Pose
from skilldsl.scenes.shapes import TAG_LIFT_M

#: OpenCV predefined dictionary used for every tag in the cell.
DICTIONARY_NAME = "DICT_6X6_50"
#: Side of the black square of a tag [m].
DEFAULT_MARKER_SIZE_M = 0.030
#: Cells of the marker grid across the black square: 6 data bits + 1 border bit on each side.
MARKER_CELLS = 8
#: White margin around the black square, in cells.
QUIET_ZONE_CELLS = 1
#: Texture pixels per cell (nearest-neighbour sampling keeps edges sharp).
PIXELS_PER_CELL = 16
#: Height of the quad above its parent's surface [m], so that the tag is not hidden in the surface.
DEFAULT_LIFT_M = TAG_LIFT_M


def aruco_dictionary(name: str = DICTIONARY_NAME) -> cv2.aruco.Dictionary:
    """The OpenCV predefined dictionary called ``name`` (e.g. ``"DICT_6X6_50"``)."""
    try:
        return cv2.aruco.getPredefinedDictionary(getattr(cv2.aruco, name))
    except AttributeError:
        raise ValueError(f"unknown ArUco dictionary {name!r}") from None


def marker_image(marker_id: int, dictionary: str = DICTIONARY_NAME, pixels_per_cell: int = PIXELS_PER_CELL,
                 quiet_zone_cells: int = QUIET_ZONE_CELLS) -> np.ndarray:
    """Greyscale uint8 image of tag ``marker_id`` with its white quiet zone, ready to print or to texture."""
    dict_ = aruco_dictionary(dictionary)
    n_codes = dict_.bytesList.shape[0]
    if not 0 <= marker_id < n_codes:
        raise ValueError(f"marker id {marker_id} is outside {dictionary} (0..{n_codes - 1})")
    side = MARKER_CELLS * pixels_per_cell
    tag = cv2.aruco.generateImageMarker(dict_, int(marker_id), side, borderBits=1)
    margin = quiet_zone_cells * pixels_per_cell
    return cv2.copyMakeBorder(tag, margin, margin, margin, margin, cv2.BORDER_CONSTANT, value=255)


def cache_dir() -> Path:
    """Directory for generated textures: ``$SKILLDSL_CACHE`` or ``~/.cache/skilldsl``, else a temp dir."""
    candidates = [os.environ.get("SKILLDSL_CACHE"), Path.home() / ".cache" / "skilldsl",
                  Path(tempfile.gettempdir()) / "skilldsl-cache"]
    for base in candidates:
        if base is None:
            continue
        path = Path(base) / "markers"
        try:
            path.mkdir(parents=True, exist_ok=True)
        except OSError:
            continue
        if os.access(path, os.W_OK):
            return path
    raise OSError("no writable cache directory for marker textures")


def marker_texture_path(marker_id: int, dictionary: str = DICTIONARY_NAME) -> Path:
    """PNG texture of tag ``marker_id`` in the cache (written once; safe with parallel workers)."""
    path = cache_dir() / f"{dictionary.lower()}_{marker_id:03d}_q{QUIET_ZONE_CELLS}_p{PIXELS_PER_CELL}.png"
    if not path.exists():
        image = cv2.cvtColor(marker_image(marker_id, dictionary), cv2.COLOR_GRAY2BGR)
        tmp = path.with_suffix(f".{os.getpid()}.tmp.png")
        if not cv2.imwrite(str(tmp), image):
            raise OSError(f"cannot write marker texture {tmp}")
        os.replace(tmp, path)
    return path


@dataclass(frozen=True)
class MarkerHandle:
    """A tag in a PyBullet world.

    ``parent_body`` is -1 for a fixed tag (then ``local_pose`` is the world pose); ``parent_link`` -1 means
    the parent's base. ``local_pose`` is the tag frame (centre of the printed face) in the parent frame;
    ``quad_body`` is the visual-only body that draws it.
    """

    client: int
    marker_id: int
    size_m: float
    parent_body: int
    parent_link: int
    local_pose: Pose
    quad_body: int
    dictionary: str = DICTIONARY_NAME

    def sync(self) -> None:
        """Move the quad to its parent's current pose (no physical effect)."""
        if self.parent_body < 0:
            return
        pose = _parent_pose(self.client, self.parent_body, self.parent_link) * self.local_pose
        p.resetBasePositionAndOrientation(self.quad_body, pose.position, pose.quaternion,
                                          physicsClientId=self.client)


def sync_markers(handles) -> None:
    """Move every attached quad in ``handles`` onto its parent; call before rendering."""
    for handle in handles:
        handle.sync()


def _parent_pose(client: int, body: int, link: int) -> Pose:
    if link < 0:
        position, quaternion = p.getBasePositionAndOrientation(body, physicsClientId=client)
    else:
        state = p.getLinkState(body, link, computeForwardKinematics=1, physicsClientId=client)
        position, quaternion = state[4], state[5]
    return Pose(position, quaternion)


# PyBullet 3.2.7 keeps a reference to every list it is given as mesh data (a reference leak in its C code: 13
# lists per marker quad, ~80 per episode). Given the same lists every time, nothing accumulates: the mesh data
# are made once per size (tests/reliability/test_soak.py counts the lists).
@cache
def _quad_mesh(side_m: float, lift_m: float) -> dict:
    """Vertices, indices, uvs and normals of a square of side ``side_m`` at height ``lift_m``, facing +z.

    PyBullet samples textures OpenGL-style (v = 0 is the image's bottom row), so v = 1 at +y puts the image's
    top row at +y of the marker frame.
    """
    h = side_m / 2.0
    vertices = [[-h, h, lift_m], [h, h, lift_m], [h, -h, lift_m], [-h, -h, lift_m]]
    uvs = [[0.0, 1.0], [1.0, 1.0], [1.0, 0.0], [0.0, 0.0]]
    # Counter-clockwise seen from +z (the face's outward side).
    indices = [0, 3, 2, 0, 2, 1]
    normals = [[0.0, 0.0, 1.0]] * 4
    return {"vertices": vertices, "indices": indices, "uvs": uvs, "normals": normals}


def _create_quad(client: int, marker_id: int, size_m: float, pose: Pose, lift_m: float,
                 dictionary: str) -> int:
    if not size_m > 0:
        raise ValueError(f"marker size must be positive, got {size_m} m")
    # One texture per quad: texture ids die with their connection, so they are not cached across worlds.
    texture = p.loadTexture(str(marker_texture_path(marker_id, dictionary)), physicsClientId=client)
    side = size_m * (MARKER_CELLS + 2 * QUIET_ZONE_CELLS) / MARKER_CELLS
    shape = p.createVisualShape(p.GEOM_MESH, rgbaColor=[1, 1, 1, 1], specularColor=[0, 0, 0],
                                physicsClientId=client, **_quad_mesh(side, lift_m))
    if shape < 0:
        raise RuntimeError("pybullet could not create the marker quad")
    body = p.createMultiBody(baseMass=0.0, baseCollisionShapeIndex=-1, baseVisualShapeIndex=shape,
                             basePosition=pose.position, baseOrientation=pose.quaternion,
                             physicsClientId=client)
    p.changeVisualShape(body, -1, textureUniqueId=texture, physicsClientId=client)
    return body


def attach_marker(client: int, body_id: int, marker_id: int, size_m: float = DEFAULT_MARKER_SIZE_M,
                  local_pose: Pose | None = None, *, link_index: int = -1, lift_m: float = DEFAULT_LIFT_M,
                  dictionary: str = DICTIONARY_NAME) -> MarkerHandle:
    """Put tag ``marker_id`` (black square ``size_m`` wide) on ``body_id`` at ``local_pose``.

    ``local_pose`` is the face of the surface the tag lies on (z out of the surface) in the parent's base
    (or ``link_index``) frame; the quad is drawn ``lift_m`` above it and the handle's pose is the quad's.
    """
    local = (local_pose or Pose(np.zeros(3))).translated([0.0, 0.0, lift_m])
    world = _parent_pose(client, body_id, link_index) * local
    quad = _create_quad(client, marker_id, size_m, world, 0.0, dictionary)
    return MarkerHandle(client, int(marker_id), float(size_m), int(body_id), int(link_index), local, quad,
                        dictionary)


def add_fixed_marker(client: int, marker_id: int, size_m: float = DEFAULT_MARKER_SIZE_M,
                     world_pose: Pose | None = None, *, lift_m: float = DEFAULT_LIFT_M,
                     dictionary: str = DICTIONARY_NAME) -> MarkerHandle:
    """A tag fixed in the world (a spot on the table) at ``world_pose`` (z up out of the table)."""
    pose = (world_pose or Pose(np.zeros(3))).translated([0.0, 0.0, lift_m])
    quad = _create_quad(client, marker_id, size_m, pose, 0.0, dictionary)
    return MarkerHandle(client, int(marker_id), float(size_m), -1, -1, pose, quad, dictionary)


def remove_marker(handle: MarkerHandle) -> None:
    """Delete the quad of ``handle`` from its world."""
    p.removeBody(handle.quad_body, physicsClientId=handle.client)


def marker_pose_ground_truth(client: int, handle: MarkerHandle) -> Pose:
    """True pose of the tag (centre of its face, marker frame) in the world, from the simulator state.

    FOR SCORING AND TESTS ONLY: control code must not call this; it uses perception's estimates.
    """
    if handle.parent_body < 0:
        return handle.local_pose
    return _parent_pose(client, handle.parent_body, handle.parent_link) * handle.local_pose
