"""Hand-eye views collected with the arm through the real SDK (the stand-in's arm; a camera that renders the
board from where the stand-in's arm holds it) give the mount the camera was rendered with."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from skilldsl.calibration.collect import collect_views
from skilldsl.calibration.hand_eye import calibrate_hand_eye
from skilldsl.calibration.simulated import board_pose
from skilldsl.cameras.board import BoardDetector, BoardSpec
from skilldsl.cameras.sources import CameraSource, Shot
from skilldsl.geometry import Pose
from skilldsl.sim.boards import add_board
from skilldsl.sim.camera import WristCamera
from skilldsl.sim.description import load_robot
from skilldsl.sim.kinematics import ArmKinematics
from skilldsl.sim.world import World, WorldConfig
from skilldsl.xarm.connect import connect_xarm

SPEC = BoardSpec.parse("charuco:9x7,0.03,0.022")


class BoardCamera(CameraSource):
    """The wrist camera of the stand-in's arm: the board rendered from the camera pose of its joints."""

    def __init__(self, controller, mount: Pose) -> None:
        self.controller, self.mount = controller, mount
        self.world = World(WorldConfig())
        add_board(self.world.client, SPEC, board_pose(SPEC))
        self.camera = WristCamera(self.world.client, rgb_noise_std=2.0, seed=3)
        self.kinematics = ArmKinematics(description=load_robot("xarm6"))

    def grab(self) -> Shot:
        pose = self.kinematics.fk(self.controller.joints()) * self.mount
        frame = self.camera.render(pose)
        return Shot("frame", replace(frame, camera_pose=Pose(np.zeros(3))))

    def close(self) -> None:
        self.kinematics.close()
        self.world.close()


def test_views_collected_through_the_sdk_give_the_mount_back(standin_factory):
    description = load_robot("xarm6")
    standin = standin_factory(q0=description.home_q)
    camera = BoardCamera(standin.controller, description.camera_mount)
    robot = connect_xarm(standin.address, description, camera)
    try:
        views = collect_views(robot, robot.camera_frame, BoardDetector(SPEC), description.camera_mount, count=5,
                              seed=1, slowdown=1.0)
    finally:
        robot.close()
    assert len(views) >= 4
    result = calibrate_hand_eye([v.tcp for v in views], [v.board_in_camera for v in views])
    distance, angle = result.mount.distance_to(description.camera_mount)
    assert distance < 0.002 and angle < 0.5, (distance, angle)      # measured 0.5 mm / 0.08 deg (5 views)
    assert np.abs(standin.controller.joints() - description.home_q).max() < 0.01     # back where it started
