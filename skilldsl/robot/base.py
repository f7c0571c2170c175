"""The Robot interface the behaviour-tree leaves talk to.

Two implementations: :class:`skilldsl.robot.kinematic.KinematicRobot` (no physics, perfect tracking, marker
poses from a scene file) for dry runs and fast tests, and the PyBullet xArm6 in :mod:`skilldsl.sim`.

The runtime ticks the tree, then calls :meth:`Robot.advance` for one tick period: motion happens there, on
the robot's own clock (simulation time in simulation). Motions are non-blocking: ``execute`` starts one,
``motion()`` reports how it is going, ``stop`` halts it.
"""

from __future__ import annotations

import abc
import enum
from dataclasses import dataclass, field

import numpy as np

from skilldsl.demos import Trajectory
from skilldsl.geometry import Pose


class MotionStatus(enum.Enum):
    IDLE = "idle"          # nothing commanded since the last stop
    RUNNING = "running"
    SUCCEEDED = "succeeded"
    FAILED = "failed"      # refused before moving (safety check) or aborted (collision, tracking loss)


@dataclass
class MotionState:
    status: MotionStatus
    message: str = ""


class MotionRefused(Exception):
    """A trajectory failed the safety check (workspace, joint limits, velocity) and was not executed.

    Besides its message, a refusal may say ``problem`` (what is wrong with the path, in a few words: "the
    path leaves the arm's reach"), ``at`` (when, in seconds from the trajectory's start) and ``detail`` (the
    figures), for those who report it in their own words (``skilldsl check --plan``)."""

    def __init__(self, message: str, problem: str | None = None, at: float | None = None,
                 detail: str | None = None):
        super().__init__(message)
        self.problem, self.at, self.detail = problem, at, detail


def check_trajectory_shape(trajectory: Trajectory) -> None:
    """Refuse a trajectory no robot can run: empty, with NaN or inf values, or with times not increasing."""
    if len(trajectory) == 0:
        raise MotionRefused("the trajectory is empty")
    arrays = (trajectory.t, trajectory.position, trajectory.quaternion, trajectory.gripper)
    if not all(np.all(np.isfinite(a)) for a in arrays):
        raise MotionRefused("the trajectory contains non-finite values (NaN or inf)")
    if np.any(np.diff(trajectory.t) <= 0):
        raise MotionRefused("trajectory times are not strictly increasing")


@dataclass
class CameraFrame:
    """One wrist-camera image: ``rgb`` (H, W, 3) uint8, ``depth`` (H, W) metres or None (a colour camera),
    ``intrinsics`` 3x3, and ``camera_pose`` the camera frame (OpenCV convention: z forward, y down) in the
    robot base frame. ``distortion`` holds OpenCV's distortion coefficients (k1, k2, p1, p2[, k3...]) of a
    real lens; None for an ideal pinhole (the simulated camera)."""

    rgb: np.ndarray
    depth: np.ndarray | None
    intrinsics: np.ndarray
    camera_pose: Pose
    time: float = 0.0
    distortion: np.ndarray | None = None


@dataclass
class MarkerObservation:
    """A marker pose estimated from perception, in the robot base frame."""

    marker_id: int
    pose: Pose
    time: float
    frames: int = 1
    extra: dict = field(default_factory=dict)


class Robot(abc.ABC):
    """What a skilldsl tree can ask of a robot."""

    #: seconds of the robot's clock per control step
    control_period: float = 0.02

    @property
    @abc.abstractmethod
    def time(self) -> float:
        """The robot's clock [s]."""

    @abc.abstractmethod
    def advance(self, seconds: float) -> None:
        """Let ``seconds`` of robot time pass, executing the active motion."""

    @abc.abstractmethod
    def tcp_pose(self) -> Pose:
        """Current TCP pose in the base frame (from joint encoders / forward kinematics)."""

    @abc.abstractmethod
    def execute(self, trajectory: Trajectory) -> None:
        """Start tracking ``trajectory`` (its times are relative to now). Raises :class:`MotionRefused`."""

    @abc.abstractmethod
    def motion(self) -> MotionState:
        """State of the last motion (trajectory or gripper) started."""

    @abc.abstractmethod
    def stop(self) -> None:
        """Halt any motion now; the arm holds its current pose."""

    @abc.abstractmethod
    def set_gripper(self, opening: float) -> None:
        """Command the gripper opening in [0, 1] (1 = open); a motion reported by :meth:`motion`."""

    @abc.abstractmethod
    def gripper_opening(self) -> float:
        """Measured gripper opening in [0, 1]."""

    @abc.abstractmethod
    def holding(self) -> bool:
        """Whether the gripper is closed on an object, from the gripper's own sensing (finger width/force)."""

    @abc.abstractmethod
    def observe_markers(self) -> dict[int, MarkerObservation]:
        """Markers seen now by perception, by id (base frame). Unseen markers are absent, never guessed."""

    def camera_frame(self) -> CameraFrame | None:
        """The latest wrist-camera image, or None for robots without a camera."""
        return None

    def wrench(self) -> np.ndarray:
        """Wrist force/torque [Fx, Fy, Fz, Tx, Ty, Tz] in N and N m (zero where there is no sensor)."""
        return np.zeros(6)

    def force(self) -> np.ndarray:
        """The force part [Fx, Fy, Fz] (N) of :meth:`wrench`: the same reading (robots whose sensor can skip the
        torques, such as the simulated cell, return it cheaper)."""
        return np.asarray(self.wrench(), dtype=float)[:3]

    @property
    @abc.abstractmethod
    def home_pose(self) -> Pose:
        """The pose that ``move home`` goes to."""

    def close(self) -> None:  # noqa: B027 - optional hook, a no-op by default
        """Release resources (simulator connections)."""
