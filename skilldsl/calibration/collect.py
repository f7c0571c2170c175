"""Collecting hand-eye views with a robot: move the camera around the board, image it, note the TCP pose.

Works on any :class:`skilldsl.robot.Robot` with a way to grab a camera frame (the simulated wrist camera, a
real arm's camera source). Perception only: the board is found in the images, never read from a simulator.

1. From where the robot stands, the board is seen once; with the robot file's nominal camera mount that
   gives a rough board pose in the base frame (rough is enough: it only aims the views; that first view is
   not used, the board may be small or cut by the image's border there).
2. :func:`plan_views` spreads camera poses on a cap above the board's centre (distances, tilts from the
   board's normal, turns about the optical axis: hand-eye calibration needs rotations about several axes).
3. :func:`collect_views` moves there one by one along straight min-jerk lines through the robot's own
   safety checks (a refused view is skipped), lets the arm settle, grabs a frame and finds the board in it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from skilldsl.cameras.board import BoardDetector
from skilldsl.geometry import Pose
from skilldsl.nodes.primitives import min_jerk_line
from skilldsl.robot.base import CameraFrame, MotionRefused, MotionStatus, Robot


@dataclass(frozen=True)
class HandEyeView:
    """One view: the TCP pose (base frame, from the joint encoders), the board's pose in the camera frame
    found in ``frame``, and that fit's RMS reprojection error [px]."""

    tcp: Pose
    board_in_camera: Pose
    frame: CameraFrame
    reprojection_error_px: float


def look_at(eye, target, roll_deg: float = 0.0) -> Pose:
    """The OpenCV camera frame at ``eye`` looking at ``target`` (z forward), turned ``roll_deg`` about its
    optical axis from the orientation whose x axis is horizontal."""
    eye, target = np.asarray(eye, dtype=float), np.asarray(target, dtype=float)
    z = target - eye
    z /= np.linalg.norm(z)
    helper = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = np.cross(helper, z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    base = Rotation.from_matrix(np.column_stack([x, y, z]))
    return Pose.from_rotation(eye, base * Rotation.from_euler("z", roll_deg, degrees=True))


def plan_views(board_centre, count: int, seed: int = 0, distance=(0.32, 0.45), tilt_deg=(8.0, 30.0),
               roll_deg: float = 35.0, above: np.ndarray | None = None) -> list[Pose]:
    """``count`` camera poses looking at ``board_centre`` (base frame) from a cap above it: distances [m] and
    tilts from the vertical [deg] drawn in the ranges, azimuths spread evenly, rolls within +-``roll_deg``.
    Deterministic for a ``seed``. ``above`` is the cap's axis (default straight up)."""
    rng = np.random.default_rng(seed)
    centre = np.asarray(board_centre, dtype=float)
    up = np.array([0.0, 0.0, 1.0]) if above is None else np.asarray(above, dtype=float) / np.linalg.norm(above)
    cap = Rotation.align_vectors([up], [[0.0, 0.0, 1.0]])[0]
    poses = []
    for k in range(count):
        azimuth = 2 * np.pi * (k + rng.uniform(-0.3, 0.3)) / count
        tilt = np.radians(rng.uniform(*tilt_deg))
        direction = cap.apply([np.sin(tilt) * np.cos(azimuth), np.sin(tilt) * np.sin(azimuth), np.cos(tilt)])
        eye = centre + rng.uniform(*distance) * direction
        poses.append(look_at(eye, centre, rng.uniform(-roll_deg, roll_deg)))
    return poses


def move_to(robot: Robot, goal: Pose, settle_s: float = 0.4, timeout_s: float = 10.0,
            slowdown: float = 2.0) -> str | None:
    """Move the TCP to ``goal`` along a straight min-jerk line ``slowdown`` times slower than a ``move home``
    and let it settle; None when it got there, else why not (the refusal or failure message)."""
    start = robot.tcp_pose()
    duration = slowdown * min_jerk_line(start, goal, None, 1.0).duration
    trajectory = min_jerk_line(start, goal, duration, robot.control_period, robot.gripper_opening())
    try:
        robot.execute(trajectory)
    except MotionRefused as refusal:
        return str(refusal)
    deadline = robot.time + trajectory.duration + timeout_s
    while robot.motion().status is MotionStatus.RUNNING and robot.time < deadline:
        robot.advance(robot.control_period)
    state = robot.motion()
    if state.status is not MotionStatus.SUCCEEDED:
        robot.stop()
        return state.message or f"motion {state.status.value}"
    robot.advance(settle_s)
    return None


def capture_view(robot: Robot, grab: Callable[[], CameraFrame], detector: BoardDetector) -> HandEyeView | None:
    """The board seen from where the robot is now, or None when the image does not show enough of it."""
    tcp = robot.tcp_pose()
    frame = grab()
    found = detector.pose(frame)
    if found is None:
        return None
    board_in_camera, _, error = found
    return HandEyeView(tcp, board_in_camera, frame, error)


def collect_views(robot: Robot, grab: Callable[[], CameraFrame], detector: BoardDetector, nominal_mount: Pose,
                  count: int = 15, seed: int = 0, log: Callable[[str], None] = lambda message: None,
                  slowdown: float = 2.0) -> list[HandEyeView]:
    """Views of the board from ``count`` planned camera poses (see the module docstring); the robot ends
    where it started. ``nominal_mount`` (the camera in the TCP frame as the robot file has it) only aims;
    ``slowdown`` is :func:`move_to`'s."""
    start = robot.tcp_pose()
    first = capture_view(robot, grab, detector)
    if first is None:
        return []
    rough_board = start * nominal_mount * first.board_in_camera
    width, height = detector.spec.size_m
    centre = (rough_board * Pose([width / 2, height / 2, 0.0])).position
    views = []     # not the first: from wherever the robot stood, the board may be small or cut by the border
    for k, camera_goal in enumerate(plan_views(centre, count, seed)):
        why_not = move_to(robot, camera_goal * nominal_mount.inverse(), slowdown=slowdown)
        if why_not is not None:
            log(f"view {k + 1}: skipped ({why_not})")
            continue
        view = capture_view(robot, grab, detector)
        if view is None:
            log(f"view {k + 1}: skipped (the board is not in the image)")
            continue
        views.append(view)
    move_to(robot, start, slowdown=slowdown)
    return views
