"""A ChArUco calibration board lying in the simulated cell, for camera and hand-eye calibration.

The board is a visual-only textured quad (no collision, no mass) drawn from the board's own image
(:meth:`skilldsl.cameras.board.BoardSpec.image`) with a white margin. Its pose is the OpenCV board frame of
:mod:`skilldsl.cameras.board` (origin at the top-left corner of the squares, x right, y down the image, z into
the board): a board lying face up on the table has its z axis pointing down.

Calibration never reads where the board is: the board's pose comes from the rendered images
(:class:`skilldsl.cameras.board.BoardDetector`); the tests compare it with :attr:`Board.pose`, the truth.
"""

from __future__ import annotations

import hashlib
import os
from dataclasses import dataclass

import cv2
import numpy as np
import pybullet as p

from skilldsl.cameras.board import BoardSpec
from skilldsl.geometry import Pose
from skilldsl.sim.markers import cache_dir

#: texture pixels per square (TinyRenderer samples the nearest texel: enough to keep the markers' bits sharp)
PIXELS_PER_SQUARE = 96
#: white margin around the squares, in squares
MARGIN_SQUARES = 0.5


@dataclass(frozen=True)
class Board:
    """A board in a world: its spec, its quad body and its true pose (the board frame in the world)."""

    spec: BoardSpec
    body: int
    pose: Pose


def face_up(position, yaw_deg: float = 0.0) -> Pose:
    """The board frame of a board lying face up with its top-left corner at ``position`` [m] (world), its
    x axis turned ``yaw_deg`` from the world's x: z points down into the table."""
    return Pose(position).rotated([0.0, 0.0, 1.0], np.radians(yaw_deg)).rotated([1.0, 0.0, 0.0], np.pi)


def add_board(client: int, spec: BoardSpec, pose: Pose) -> Board:
    """Draw the board ``spec`` with its board frame at ``pose`` in the world of ``client``."""
    texture = p.loadTexture(str(_texture_path(spec)), physicsClientId=client)
    width, height = spec.size_m
    margin = MARGIN_SQUARES * spec.square_m
    x0, y0, x1, y1 = -margin, -margin, width + margin, height + margin
    # board coordinates; PyBullet's v = 0 is the image's bottom row, so the image's top row (board y = 0) is v = 1.
    # Triangles counter-clockwise seen from -z, the side a camera looks at.
    shape = p.createVisualShape(
        p.GEOM_MESH, rgbaColor=[1, 1, 1, 1], specularColor=[0, 0, 0], physicsClientId=client,
        vertices=[[x0, y0, 0.0], [x1, y0, 0.0], [x1, y1, 0.0], [x0, y1, 0.0]],
        uvs=[[0.0, 1.0], [1.0, 1.0], [1.0, 0.0], [0.0, 0.0]], indices=[0, 2, 1, 0, 3, 2],
        normals=[[0.0, 0.0, -1.0]] * 4)
    if shape < 0:
        raise RuntimeError("pybullet could not create the board's quad")
    body = p.createMultiBody(baseMass=0.0, baseCollisionShapeIndex=-1, baseVisualShapeIndex=shape,
                             basePosition=pose.position, baseOrientation=pose.quaternion, physicsClientId=client)
    p.changeVisualShape(body, -1, textureUniqueId=texture, physicsClientId=client)
    return Board(spec, body, pose)


def _texture_path(spec: BoardSpec):
    key = hashlib.sha1(f"{spec}|{PIXELS_PER_SQUARE}|{MARGIN_SQUARES}".encode()).hexdigest()[:12]
    path = cache_dir() / f"charuco_{key}.png"
    if not path.exists():
        image = cv2.cvtColor(spec.image(PIXELS_PER_SQUARE, MARGIN_SQUARES), cv2.COLOR_GRAY2BGR)
        tmp = path.with_suffix(f".{os.getpid()}.tmp.png")
        if not cv2.imwrite(str(tmp), image):
            raise OSError(f"cannot write board texture {tmp}")
        os.replace(tmp, path)
    return path


def place_board(robot, spec: BoardSpec, pose: Pose) -> Board:
    """Lay the board ``spec`` at ``pose`` in the world of the simulated robot ``robot`` (a PyBulletRobot)."""
    return add_board(robot.world.client, spec, pose)
