"""Making the xArm robot kind: a real arm at an address, or its dry run in the simulated cell.

``skilldsl run TASK --robot xarm --address 192.168.1.208 --camera wrist.yaml --camera-source 0`` drives the
arm; ``--dry-run`` (no address needed) runs the same driver against the simulated controller and the
simulated cell's arm, wrist camera and scene, and sends nothing anywhere.
"""

from __future__ import annotations

import contextlib
import logging
import sys

from skilldsl.errors import UserError
from skilldsl.xarm.clock import SimulatedClock, WallClock
from skilldsl.xarm.driver import XArmConfig, XArmRobot

DEFAULT_ARM = "xarm6"


def make_xarm(scene=None, seed: int = 0, arm=None, address: str | None = None, dry_run: bool = False,
              camera: str | None = None, camera_source: str | None = None, speed_scale: float = 1.0,
              ft_sensor: bool = False) -> XArmRobot:
    """The xArm robot kind (see the module docstring); arguments as ``skilldsl run`` takes them."""
    from skilldsl.sim.description import load_robot

    description = load_robot(arm or DEFAULT_ARM)
    if dry_run:
        if address or camera or camera_source:
            raise UserError("--dry-run uses the simulated cell's arm and camera: drop --address, --camera and "
                            "--camera-source")
        return dry_run_xarm(scene, seed, description, speed_scale, ft_sensor)
    if not address:
        raise UserError("--robot xarm needs --address IP (the controller's), or --dry-run")
    if bool(camera) != bool(camera_source):
        raise UserError("the wrist camera needs both --camera FILE (its intrinsics) and --camera-source SOURCE")
    sizes = _marker_sizes(scene)
    source = None
    if camera:
        from skilldsl.cameras.model import load_camera
        from skilldsl.cameras.sources import open_source

        source = open_source(camera_source, load_camera(camera))
    config = XArmConfig(speed_scale=speed_scale, ft_sensor=ft_sensor, marker_sizes=sizes)
    return connect_xarm(address, description, source, config)


def connect_xarm(address: str, description, camera=None, config: XArmConfig | None = None) -> XArmRobot:
    """The real arm at ``address`` through the SDK, enabled and in servo mode."""
    from skilldsl.xarm import sdk

    with _sdk_output_to_stderr():
        api = sdk.connect(address)
    robot = XArmRobot(api, description, WallClock(), camera, config, address=address)
    try:
        robot.enable()
    except BaseException:
        robot.close()
        raise
    return robot


def dry_run_xarm(scene, seed: int, description, speed_scale: float = 1.0, ft_sensor: bool = False) -> XArmRobot:
    """The driver on the simulated controller driving the simulated cell's arm (physics, scene, camera)."""
    from skilldsl.cameras.sources import RobotCamera
    from skilldsl.scenes.load import load_scene
    from skilldsl.sim import PyBulletRobot
    from skilldsl.xarm.controller import PyBulletArm, SimulatedController
    from skilldsl.xarm.simulated_api import SimulatedXArmAPI

    cell = PyBulletRobot(scene=load_scene(scene, "pybullet"), seed=seed, arm=description)
    controller = SimulatedController(PyBulletArm(cell), ft_sensor=ft_sensor)
    config = XArmConfig(speed_scale=speed_scale, ft_sensor=ft_sensor, marker_sizes=cell.scene.marker_sizes())
    robot = XArmRobot(SimulatedXArmAPI(controller), description, SimulatedClock(controller.step), RobotCamera(cell),
                      config, address="the simulated xArm (dry run)")
    robot.enable()
    return robot


def _marker_sizes(scene) -> dict:
    """Tag sizes by id from a scene file's description of the real cell (none: every tag 30 mm)."""
    if scene is None:
        return {}
    from skilldsl.scenes.load import load_scene

    spec = load_scene(scene, "pybullet")
    sizes = {o.marker_id: spec.tag_size(o.tag.size_m if o.tag else None)
             for o in spec.objects if o.marker_id is not None}
    sizes.update({s.marker_id: spec.tag_size(s.size_m) for s in spec.spots})
    sizes.update({m.marker_id: spec.tag_size(m.size_m) for m in spec.markers})
    return sizes


@contextlib.contextmanager
def _sdk_output_to_stderr():
    """The SDK prints its banner and logs to stdout: keep stdout for skilldsl's results (``--json``)."""
    from skilldsl.xarm.sdk import sdk_module

    logger = getattr(sdk_module("xarm.core.utils.log"), "logger", None)
    for handler in getattr(logger, "handlers", []):
        if isinstance(handler, logging.StreamHandler):
            handler.setStream(sys.stderr)
    with contextlib.redirect_stdout(sys.stderr):
        yield
