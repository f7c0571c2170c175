"""Images of a ChArUco board rendered by the simulated wrist camera from camera poses a test chooses."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from skilldsl.calibration.collect import look_at
from skilldsl.cameras.board import BoardSpec
from skilldsl.geometry import Pose
from skilldsl.sim.boards import add_board, face_up
from skilldsl.sim.camera import WristCamera
from skilldsl.sim.world import World, WorldConfig

#: 48 inner corners: with the 24 of a 7 x 5 board the principal point came back only within 1.5 %
SPEC = BoardSpec.parse("charuco:9x7,0.03,0.022")
BOARD = face_up([0.305, 0.105, 0.002])        # its centre at (0.44, 0.0) on the table, 2 mm thick
CENTRE = (BOARD * Pose([0.135, 0.105, 0.0])).position


def varied_poses(count: int, seed: int = 0) -> list[Pose]:
    """Camera poses 0.3-0.5 m from the board, tilted 15, 30 or 45 deg from facing it, aimed at points across
    it (so that the board falls in different parts of the image), turned about the optical axis."""
    rng = np.random.default_rng(seed)
    poses = []
    for k in range(count):
        azimuth = 2 * np.pi * k / count
        tilt = np.radians((15.0, 30.0, 45.0)[k % 3])
        direction = np.array([np.sin(tilt) * np.cos(azimuth), np.sin(tilt) * np.sin(azimuth), np.cos(tilt)])
        eye = CENTRE + rng.uniform(0.30, 0.50) * direction
        aim = CENTRE + np.array([*rng.uniform(-0.06, 0.06, 2), 0.0])
        poses.append(look_at(eye, aim, rng.uniform(-30.0, 30.0)))
    return poses


def render_board_views(folder: Path, poses: list[Pose], width: int = 640, height: int = 480,
                       noise: float = 2.0) -> tuple[list[Path], np.ndarray]:
    """PNG files of the board seen from ``poses`` (camera frames in the world) and the camera's true K."""
    folder.mkdir(parents=True, exist_ok=True)
    with World(WorldConfig()) as world:
        add_board(world.client, SPEC, BOARD)
        camera = WristCamera(world.client, width, height, rgb_noise_std=noise, seed=1)
        files = []
        for k, pose in enumerate(poses):
            path = folder / f"view_{k:02d}.png"
            cv2.imwrite(str(path), cv2.cvtColor(camera.render(pose).rgb, cv2.COLOR_RGB2BGR))
            files.append(path)
        return files, camera.intrinsics
