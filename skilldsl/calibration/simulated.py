"""Calibration in the simulated cell: a board on the table, the wrist camera, the arm moving between views.

``skilldsl calibrate hand-eye --sim`` collects its views here, as it would on a real arm: the board is found
in the rendered images and the TCP poses come from the joint encoders; where the board lies
(:data:`BOARD_CENTRE`) only decides what the camera sees, and is read by nothing but the tests.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from skilldsl.calibration.collect import HandEyeView, collect_views
from skilldsl.cameras.board import BoardDetector, BoardSpec
from skilldsl.cameras.model import CameraModel
from skilldsl.geometry import Pose

#: where the board's centre lies on the table [m, base frame] and how it is turned (its x axis along -y):
#: under the wrist camera at the xArm6's home pose, far enough from the base for views from every side
BOARD_CENTRE, BOARD_YAW_DEG = (0.38, 0.0), -90.0


def board_pose(spec: BoardSpec, centre=None, yaw_deg: float = BOARD_YAW_DEG) -> Pose:
    """The board frame of a board lying face up with its centre at ``centre`` (x, y on the table; default
    :data:`BOARD_CENTRE`)."""
    from skilldsl.sim.boards import face_up

    centre = BOARD_CENTRE if centre is None else centre
    width, height = spec.size_m
    placed = face_up([0.0, 0.0, 0.0], yaw_deg)
    corner = np.array([*centre, 0.0005]) - placed.rotation.apply([width / 2, height / 2, 0.0])
    return face_up(corner, yaw_deg)


def simulated_cell(spec: BoardSpec, arm=None, seed: int = 0, rgb_noise: float = 2.0):
    """A PyBullet cell (empty table, the arm of the robot file ``arm``) with the board on the table, and the
    board (its true pose is for tests)."""
    from skilldsl.sim import PyBulletRobot
    from skilldsl.sim.boards import place_board
    from skilldsl.sim.description import load_robot
    from skilldsl.sim.robot import RobotConfig

    description = load_robot(arm)
    config = RobotConfig.for_arm(description, camera_rgb_noise=rgb_noise)
    robot = PyBulletRobot(None, seed=seed, config=config, arm=description)
    return robot, place_board(robot, spec, board_pose(spec))


def collect_simulated_views(spec: BoardSpec, arm=None, count: int = 12, seed: int = 0, rgb_noise: float = 2.0,
                            camera: CameraModel | None = None, log: Callable[[str], None] = lambda m: None
                            ) -> list[HandEyeView]:
    """Hand-eye views in the simulated cell; ``camera`` (a calibrated camera file) replaces the simulated
    camera's own intrinsics in the pose estimates, as on a real arm."""
    from dataclasses import replace

    robot, _ = simulated_cell(spec, arm, seed, rgb_noise)
    try:
        def grab():
            frame = robot.camera_frame()
            if camera is None:
                return frame
            return replace(frame, intrinsics=camera.matrix, distortion=camera.distortion_array)

        return collect_views(robot, grab, BoardDetector(spec), robot.description.camera_mount, count, seed, log)
    finally:
        robot.close()
