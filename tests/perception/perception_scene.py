"""A minimal PyBullet cell for perception tests: a floor, a table, a box with tags on two faces, a table tag.

The box is rotated about z so that the tags' axes are not aligned with the world's; nothing here depends on
the robot modules.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pybullet as p
import pybullet_data
import pytest
from scipy.spatial.transform import Rotation

from skilldsl.geometry import Pose
from skilldsl.sim.markers import MarkerHandle, add_fixed_marker, attach_marker

TABLE_TOP_Z = 0.02
BOX_HALF = np.array([0.04, 0.04, 0.03])
#: camera optical axis pointing straight down (OpenCV frame: z forward), image x along world x
LOOK_DOWN = Rotation.from_euler("x", 180, degrees=True)


@dataclass
class Cell:
    client: int
    box: int
    top: MarkerHandle      # id 7 on the box's top face
    side: MarkerHandle     # id 11 on the box's +x face
    spot: MarkerHandle     # id 3 fixed on the table


def view_pose(target: np.ndarray, distance: float, tilt_deg: float, azimuth_deg: float,
              normal_rotation: Rotation | None = None) -> Pose:
    """Camera pose looking at ``target`` from ``distance`` [m], ``tilt_deg`` off the face normal.

    ``normal_rotation`` turns the +z face normal into the face's normal (identity for a face looking up).
    """
    normal_rotation = Rotation.identity() if normal_rotation is None else normal_rotation
    view = normal_rotation * Rotation.from_euler("z", azimuth_deg, degrees=True) * Rotation.from_euler(
        "x", tilt_deg, degrees=True) * LOOK_DOWN
    return Pose(np.asarray(target) - view.apply([0.0, 0.0, distance]), view.as_quat())


def _box(client: int, half, position, yaw_deg: float, mass: float, rgba) -> int:
    col = p.createCollisionShape(p.GEOM_BOX, halfExtents=list(half), physicsClientId=client)
    vis = p.createVisualShape(p.GEOM_BOX, halfExtents=list(half), rgbaColor=rgba, physicsClientId=client)
    quat = Rotation.from_euler("z", yaw_deg, degrees=True).as_quat()
    return p.createMultiBody(mass, col, vis, basePosition=list(position), baseOrientation=quat,
                             physicsClientId=client)


@pytest.fixture(scope="module")
def cell():
    client = p.connect(p.DIRECT)
    p.setAdditionalSearchPath(pybullet_data.getDataPath(), physicsClientId=client)
    p.setGravity(0, 0, -9.81, physicsClientId=client)
    p.loadURDF("plane.urdf", physicsClientId=client)
    _box(client, [0.5, 0.5, TABLE_TOP_Z / 2], [0.4, 0.0, TABLE_TOP_Z / 2], 0.0, 0.0, [0.55, 0.55, 0.55, 1])
    box = _box(client, BOX_HALF, [0.4, 0.0, TABLE_TOP_Z + BOX_HALF[2]], 25.0, 0.3, [0.6, 0.45, 0.3, 1])
    top = attach_marker(client, box, 7, 0.03, Pose([0.0, 0.0, BOX_HALF[2]]))
    # +x face: marker z along box +x, marker y up (box +z).
    side_rot = Rotation.from_matrix(np.column_stack([[0, 1, 0], [0, 0, 1], [1, 0, 0]]))
    side = attach_marker(client, box, 11, 0.03, Pose([BOX_HALF[0], 0.0, 0.0], side_rot.as_quat()))
    spot = add_fixed_marker(client, 3, 0.03, Pose([0.4, 0.15, TABLE_TOP_Z]))
    yield Cell(client, box, top, side, spot)
    p.disconnect(client)
