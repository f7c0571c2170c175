"""A robot without physics, for dry runs and fast tests.

The :class:`KinematicRobot` tracks every trajectory perfectly (the TCP pose is the trajectory sampled at the
robot's clock), moves its gripper at a finite speed, and lives in a *scene* of ArUco markers whose poses come
from a file. Markers on graspable objects are picked up when the gripper closes with the TCP within
``grasp_radius`` of them, and then move rigidly with the TCP until the gripper opens again.

This is a dry-run world: :meth:`KinematicRobot.observe_markers` returns the scene's visible markers the way
perception would (the held ones where the TCP has carried them), nothing more. Its scene is any scene of
the shared format (docs/scenes.md: objects, spots and markers become markers where the simulated cell draws
their tags, :mod:`skilldsl.scenes.kinematic`); the options below are the kinematic robot's own, e.g.::

    home: {position: [0.3, 0.0, 0.4], rpy_deg: [180, 0, 0]}
    start: {position: [0.3, 0.0, 0.3], rpy_deg: [180, 0, 0]}     # default: home
    grasp_radius: 0.04                                            # m, default 0.04
    workspace: {min: [-1, -1, 0], max: [1, 1, 1.2]}               # optional: refuse motions outside it
    wrench: [0, 0, 0, 0, 0, 0]                                    # optional constant F/T reading
    markers:
      3: {position: [0.4, 0.1, 0.05], rpy_deg: [0, 0, 90], graspable: true, width: 0.4,
          grasp_point: [0, 0.053, -0.035]}                        # in the tag's axes [m], default origin
      7: {position: [0.5, -0.2, 0.0], quaternion: [0, 0, 0, 1], visible: false}

Orientations are given either as ``rpy_deg`` (roll, pitch, yaw in degrees about the fixed x, y, z axes) or as
a unit ``quaternion`` in x, y, z, w order. ``width`` is the gripper opening (0..1) at which the fingers stop
on that object; ``grasp_point`` is where on the object the TCP must be to grasp it, in the marker's own
axes (a tag on a tab at a container's rim is a few centimetres from the container's axis).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

from skilldsl.demos import Trajectory
from skilldsl.errors import UserError
from skilldsl.geometry import Pose
from skilldsl.robot.base import (
    MarkerObservation,
    MotionRefused,
    MotionState,
    MotionStatus,
    Robot,
    check_trajectory_shape,
)

DEFAULT_HOME = Pose([0.3, 0.0, 0.4], Rotation.from_euler("xyz", [180, 0, 0], degrees=True).as_quat())
GRIPPER_SPEED = 2.0  # opening units per second: a full stroke takes 0.5 s
CLOSED_BELOW = 0.5  # an opening below this counts as closed for grasping
_EPS = 1e-9


@dataclass
class SceneMarker:
    """One marker of the scene: ``pose`` in the base frame; graspable ones can be carried by the gripper."""

    marker_id: int
    pose: Pose
    visible: bool = True
    graspable: bool = False
    width: float = 0.4
    grasp_point: np.ndarray = field(default_factory=lambda: np.zeros(3))

    def grasp_position(self) -> np.ndarray:
        """The grasp point in the base frame [m]."""
        return self.pose.position + self.pose.rotation.apply(self.grasp_point)


@dataclass(frozen=True)
class KinematicState:
    """A :class:`KinematicRobot` at rest: its TCP, finger opening, held marker (id, pose in the TCP frame)
    and every marker's pose and visibility."""

    tcp: Pose
    opening: float
    held: tuple[int, Pose] | None
    markers: dict[int, tuple[Pose, bool]]


class KinematicRobot(Robot):
    """Perfect-tracking robot in a scene of markers (see the module docstring for the scene format).

    ``scene`` is None (no markers, default home), a scene file (docs/scenes.md), a scene name
    (``scenario1``), a :class:`~skilldsl.scenes.spec.SceneSpec`, or a dict of either form.
    ``control_period`` [s] is the robot's control step. Deterministic: no randomness anywhere.
    """

    def __init__(self, scene: str | Path | dict | None = None, control_period: float = 0.02):
        if not control_period > 0:
            raise ValueError(f"control_period must be positive, got {control_period}")
        self.control_period = float(control_period)
        spec, source = _read_scene(scene)
        self.scene_path = source
        self._home = _parse_pose(spec.get("home"), source, "home") if "home" in spec else DEFAULT_HOME
        self._pose = _parse_pose(spec["start"], source, "start") if "start" in spec else self._home
        self.grasp_radius = float(_parse_vector(spec.get("grasp_radius", 0.04), 1, source, "grasp_radius")[0])
        self._workspace = _parse_workspace(spec.get("workspace"), source)
        self._wrench = _parse_vector(spec.get("wrench", [0.0] * 6), 6, source, "wrench")
        self.markers: dict[int, SceneMarker] = _parse_markers(spec.get("markers") or {}, source)
        self._time = 0.0
        self._opening = 1.0
        self._gripper_target = 1.0
        self._held: tuple[int, Pose] | None = None  # (marker id, marker pose in the TCP frame)
        self._trajectory: Trajectory | None = None
        self._trajectory_start = 0.0
        self._slerp: Slerp | None = None
        self._motion = MotionState(MotionStatus.IDLE)
        self._motion_kind: str | None = None  # "trajectory" | "gripper"

    # --- clock ------------------------------------------------------------------------------------------
    @property
    def time(self) -> float:
        return self._time

    def advance(self, seconds: float) -> None:
        """Let ``seconds`` of robot time pass, in control steps of at most ``control_period``."""
        remaining = float(seconds)
        while remaining > _EPS:
            step = min(self.control_period, remaining)
            self._step(step)
            remaining -= step

    def _step(self, dt: float) -> None:
        self._time += dt
        if self._trajectory is not None:
            self._follow_trajectory()
        self._move_gripper(dt)
        self._update_grasp()

    # --- arm ----------------------------------------------------------------------------------------------
    def tcp_pose(self) -> Pose:
        return self._pose

    @property
    def home_pose(self) -> Pose:
        return self._home

    def execute(self, trajectory: Trajectory) -> None:
        """Start tracking ``trajectory`` (times relative to now). Refuses non-finite or out-of-workspace ones."""
        self._check(trajectory)
        self._trajectory = trajectory.with_time_offset(0.0)
        self._trajectory_start = self._time
        self._slerp = (Slerp(self._trajectory.t, Rotation.from_quat(self._trajectory.quaternion))
                       if len(trajectory) > 1 else None)
        self._motion = MotionState(MotionStatus.RUNNING)
        self._motion_kind = "trajectory"
        self._follow_trajectory()

    def _check(self, trajectory: Trajectory) -> None:
        check_trajectory_shape(trajectory)
        if self._workspace is not None:
            low, high = self._workspace
            outside = np.any((trajectory.position < low - _EPS) | (trajectory.position > high + _EPS), axis=1)
            if np.any(outside):
                index = int(np.argmax(outside))
                where = ", ".join(f"{v:.3f}" for v in trajectory.position[index])
                raise MotionRefused(f"trajectory leaves the workspace at t={trajectory.t[index]:.2f} s "
                                    f"(position {where} m)")

    def _follow_trajectory(self) -> None:
        traj = self._trajectory
        elapsed = self._time - self._trajectory_start
        if elapsed >= traj.t[-1] - _EPS or self._slerp is None:
            self._pose = traj.goal
            self._gripper_target = float(np.clip(traj.gripper[-1], 0.0, 1.0))
            self._trajectory, self._slerp = None, None
            self._motion_kind = "gripper"  # done once the fingers reach the trajectory's last opening
            self.motion()
            return
        position = np.array([np.interp(elapsed, traj.t, traj.position[:, k]) for k in range(3)])
        self._pose = Pose(position, self._slerp([elapsed]).as_quat()[0])
        self._gripper_target = float(np.clip(np.interp(elapsed, traj.t, traj.gripper), 0.0, 1.0))

    def motion(self) -> MotionState:
        if self._motion_kind == "gripper" and self._motion.status is MotionStatus.RUNNING:
            if abs(self._opening - self._gripper_stop()) < _EPS:
                self._motion = MotionState(MotionStatus.SUCCEEDED)
        return self._motion

    def stop(self) -> None:
        """Halt now: the TCP and the fingers stay where they are."""
        self._trajectory, self._slerp = None, None
        self._gripper_target = self._opening
        self._motion = MotionState(MotionStatus.IDLE)
        self._motion_kind = None

    # --- gripper ------------------------------------------------------------------------------------------
    def set_gripper(self, opening: float) -> None:
        """Move the fingers to ``opening`` in [0, 1] at :data:`GRIPPER_SPEED`; replaces any arm motion."""
        if not 0.0 <= opening <= 1.0:
            raise MotionRefused(f"gripper opening must be in [0, 1], got {opening}")
        self._trajectory, self._slerp = None, None
        self._gripper_target = float(opening)
        self._motion = MotionState(MotionStatus.RUNNING)
        self._motion_kind = "gripper"
        self.motion()

    def gripper_opening(self) -> float:
        return self._opening

    def holding(self) -> bool:
        return self._held is not None

    def _gripper_stop(self) -> float:
        """Where the fingers end up: the target, or the width of the object between them."""
        if self._held is not None:
            return max(self._gripper_target, self.markers[self._held[0]].width)
        return self._gripper_target

    def _move_gripper(self, dt: float) -> None:
        target = self._gripper_stop()
        delta = np.clip(target - self._opening, -GRIPPER_SPEED * dt, GRIPPER_SPEED * dt)
        self._opening = float(self._opening + delta)

    def _update_grasp(self) -> None:
        if self._held is not None:
            marker_id, offset = self._held
            self.markers[marker_id].pose = self._pose * offset
            if self._gripper_target > self.markers[marker_id].width + _EPS:
                self._held = None  # fingers opened beyond the object: released where it is
            return
        if self._opening >= CLOSED_BELOW:
            return
        candidate = self._nearest_graspable()
        if candidate is not None and self._opening >= candidate.width - GRIPPER_SPEED * self.control_period:
            self._held = (candidate.marker_id, self._pose.inverse() * candidate.pose)
            self._opening = max(self._opening, candidate.width)

    def _nearest_graspable(self) -> SceneMarker | None:
        best, best_distance = None, self.grasp_radius
        for marker in self.markers.values():
            if marker.graspable:
                distance = float(np.linalg.norm(marker.grasp_position() - self._pose.position))
                if distance <= best_distance:
                    best, best_distance = marker, distance
        return best

    # --- world ----------------------------------------------------------------------------------------------
    def observe_markers(self) -> dict[int, MarkerObservation]:
        return {m.marker_id: MarkerObservation(m.marker_id, m.pose, self._time)
                for m in self.markers.values() if m.visible}

    def held_marker(self) -> int | None:
        """Id of the marker being carried, if any (scene introspection for tests and reports)."""
        return None if self._held is None else self._held[0]

    def held_tilt(self) -> float:
        """The tilt [rad] of the held marker's z axis from the base's z axis: the kinematic answer to the
        wrist camera's view of a held container (its grasp is rigid, so it hangs as it was grasped)."""
        if self._held is None:
            raise LookupError("no container is held")
        z_axis = self.markers[self._held[0]].pose.rotation.apply([0.0, 0.0, 1.0])
        return float(np.arccos(np.clip(z_axis[2], -1.0, 1.0)))

    def held_offset(self) -> np.ndarray:
        """No offset (3 zeros [m]) while a marker is held: the kinematic answer to where a held container sits
        between the fingers (a marker has no walls to be caught beside; its grasp is rigid where it closed)."""
        if self._held is None:
            raise LookupError("no container is held")
        return np.zeros(3)

    def state(self) -> KinematicState:
        """Where the robot is (TCP, fingers, what it holds, where every marker is), to come back to with
        :meth:`restore` (a planner trying a branch the run did not take)."""
        return KinematicState(self._pose, self._opening, self._held,
                              {k: (m.pose, m.visible) for k, m in self.markers.items()})

    def restore(self, state: KinematicState) -> None:
        """Put the robot back in ``state`` (from :meth:`state`), at rest; the clock goes on."""
        self.stop()
        self._pose, self._opening, self._held = state.tcp, state.opening, state.held
        self._gripper_target = state.opening
        for marker_id, (pose, visible) in state.markers.items():
            self.markers[marker_id].pose, self.markers[marker_id].visible = pose, visible

    def set_marker_visible(self, marker_id: int, visible: bool) -> None:
        self._marker(marker_id).visible = bool(visible)

    def set_marker_pose(self, marker_id: int, pose: Pose) -> None:
        self._marker(marker_id).pose = pose

    def set_wrench(self, wrench) -> None:
        """Set the constant F/T reading [N, N m] returned by :meth:`wrench`."""
        self._wrench = _parse_vector(wrench, 6, None, "wrench")

    def wrench(self) -> np.ndarray:
        return self._wrench.copy()

    def _marker(self, marker_id: int) -> SceneMarker:
        try:
            return self.markers[int(marker_id)]
        except KeyError:
            raise KeyError(f"scene has no marker {marker_id}") from None


# --- scene parsing --------------------------------------------------------------------------------------------
_OWN_KEYS = {"markers", "home", "start", "grasp_radius", "workspace", "wrench"}


def _read_scene(scene) -> tuple[dict, str | None]:
    """The robot's own scene dict (options and markers by id) of a scene in the shared format
    (docs/scenes.md: a file, a scene name, a SceneSpec or its dict), or of a dict of markers."""
    from skilldsl.scenes.kinematic import kinematic_scene
    from skilldsl.scenes.load import load_scene
    from skilldsl.scenes.spec import SceneSpec

    if scene is None:
        return {}, None
    if isinstance(scene, dict) and set(scene) <= _OWN_KEYS:
        return scene, None
    source = str(scene) if isinstance(scene, (str, Path)) else None
    try:
        spec = load_scene(scene) if not isinstance(scene, SceneSpec) else scene
    except (TypeError, ValueError) as error:
        raise UserError(f"invalid scene: {error}", source) from None
    return kinematic_scene(spec), source


def _parse_vector(value, size: int, source: str | None, what: str) -> np.ndarray:
    try:
        array = np.asarray(value, dtype=float).reshape(size)
    except (TypeError, ValueError, OverflowError):
        raise UserError(f"scene: {what} must be a list of {size} numbers, got {value!r}", source) from None
    if not np.all(np.isfinite(array)):
        raise UserError(f"scene: {what} must be finite, got {value!r}", source)
    return array


def _parse_pose(spec, source: str | None, what: str) -> Pose:
    if not isinstance(spec, dict) or "position" not in spec:
        raise UserError(f"scene: {what} must be a mapping with 'position' and 'rpy_deg' or 'quaternion'", source)
    position = _parse_vector(spec["position"], 3, source, f"{what}.position")
    if "rpy_deg" in spec and "quaternion" in spec:
        raise UserError(f"scene: {what} gives both rpy_deg and quaternion; give one", source)
    if "quaternion" in spec:
        quaternion = _parse_vector(spec["quaternion"], 4, source, f"{what}.quaternion")
        if np.linalg.norm(quaternion) < 1e-9:
            raise UserError(f"scene: {what}.quaternion must be non-zero (x, y, z, w)", source)
    else:
        rpy = _parse_vector(spec.get("rpy_deg", [0.0, 0.0, 0.0]), 3, source, f"{what}.rpy_deg")
        quaternion = Rotation.from_euler("xyz", rpy, degrees=True).as_quat()
    return Pose(position, quaternion)


def _parse_workspace(spec, source: str | None) -> tuple[np.ndarray, np.ndarray] | None:
    if spec is None:
        return None
    if not isinstance(spec, dict) or set(spec) != {"min", "max"}:
        raise UserError("scene: workspace must be a mapping with 'min' and 'max' corners [m]", source)
    low = _parse_vector(spec["min"], 3, source, "workspace.min")
    high = _parse_vector(spec["max"], 3, source, "workspace.max")
    if np.any(low >= high):
        raise UserError("scene: workspace min must be below max on every axis", source)
    return low, high


def _parse_markers(spec, source: str | None) -> dict[int, SceneMarker]:
    if not isinstance(spec, dict):
        raise UserError("scene: markers must be a mapping from marker id to pose", source)
    markers = {}
    for key, entry in spec.items():
        try:
            marker_id = int(key)
        except (TypeError, ValueError):
            raise UserError(f"scene: marker ids are integers (ArUco ids), got {key!r}", source) from None
        pose = _parse_pose(entry, source, f"markers.{marker_id}")
        extra = sorted(str(key) for key in set(entry) - {"position", "rpy_deg", "quaternion", "visible", "graspable",
                                                         "width", "grasp_point"})
        if extra:
            raise UserError(f"scene: marker {marker_id} has unknown key(s) {', '.join(extra)}", source)
        width = float(_parse_vector(entry.get("width", 0.4), 1, source, f"markers.{marker_id}.width")[0])
        if not 0.0 <= width < CLOSED_BELOW:
            raise UserError(f"scene: marker {marker_id} width must be in [0, {CLOSED_BELOW}), got {width}", source)
        grasp_point = _parse_vector(entry.get("grasp_point", [0.0, 0.0, 0.0]), 3, source,
                                    f"markers.{marker_id}.grasp_point")
        markers[marker_id] = SceneMarker(marker_id, pose, bool(entry.get("visible", True)),
                                         bool(entry.get("graspable", False)), width, grasp_point)
    return markers
