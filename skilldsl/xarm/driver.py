"""The xArm as a :class:`skilldsl.robot.Robot`, through its SDK (or the dry run's simulated controller).

Motion: ``execute`` runs the simulated cell's checks (:mod:`skilldsl.robot.safety`: shape, start jump,
workspace, Cartesian speed; :func:`skilldsl.sim.safety.plan_motion`: reachability by the robot file's
kinematics, joint speeds) and the arm's own (:mod:`skilldsl.xarm.limits`), then streams the checked joint
plan in servo mode (``set_servo_angle_j``, mode 1) at the control rate from :meth:`advance`: what was checked
is what is sent. A trajectory's gripper channel is followed too. ``speed_scale`` < 1 slows every motion
down (same path, times stretched) for first runs on a new cell.

State: joint angles from the controller's 100 Hz report, the TCP by the robot file's forward kinematics (so
that the TCP, the camera mount and the plan agree); the gripper's position (polled); the F/T sensor's
external force where one is fitted (``ft_sensor``), rotated from the sensor's (flange) axes into the base
frame; the wrist camera through a :class:`skilldsl.cameras.CameraSource` with the robot file's mount.

Faults: a controller error (a collision, the emergency stop, a joint limit) or a lost connection fails the
running motion with the controller's own words and refuses every later one; ``close`` stops the arm
(``set_state(4)``) before disconnecting, which the runtime does after Ctrl-C or SIGTERM halted the tree.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from skilldsl.cameras.sources import CameraSource
from skilldsl.demos import Trajectory
from skilldsl.errors import UserError
from skilldsl.geometry import Pose
from skilldsl.robot.base import CameraFrame, MarkerObservation, MotionRefused, MotionState, MotionStatus, Robot
from skilldsl.robot.safety import SafetyLimits
from skilldsl.sim.safety import CartesianPath, JointPlan, plan_motion
from skilldsl.xarm.controller import GRIPPER_CLOSED, GRIPPER_OPEN
from skilldsl.xarm.limits import ControllerLimits
from skilldsl.xarm.sdk import controller_message


@dataclass(frozen=True)
class XArmConfig:
    """Settings of the driver: servo period [s], speed scale, safety limits, settling and gripper thresholds."""

    control_period: float = 0.01
    speed_scale: float = 1.0
    safety: SafetyLimits = SafetyLimits()
    tracking_abort_m: float = 0.04
    settle_position_m: float = 0.002
    settle_angle_deg: float = 0.5
    settle_timeout_s: float = 2.0
    arrive_tolerance_m: float = 0.01
    gripper_speed: float = 1500.0           # [pulses/s]
    gripper_poll_s: float = 0.1
    gripper_timeout_s: float = 4.0
    gripper_reached: float = 10.0           # [pulses]
    holding_margin: float = 30.0            # fingers stopped this far short of the target hold something
    observation_frames: int = 2
    ft_sensor: bool = False
    marker_sizes: dict = field(default_factory=dict)


class XArmRobot(Robot):
    """An xArm behind ``api`` (an SDK connection, :func:`skilldsl.xarm.sdk.connect`, or a
    :class:`skilldsl.xarm.simulated_api.SimulatedXArmAPI`), described by a robot file (``xarm6``), with a
    wrist ``camera`` source or none, on ``clock`` (:mod:`skilldsl.xarm.clock`). ``address`` names the arm in
    messages. Call :meth:`enable` before the first motion (``connect_xarm`` does)."""

    def __init__(self, api, description, clock, camera: CameraSource | None = None,
                 config: XArmConfig | None = None, address: str = "") -> None:
        from skilldsl.sim.kinematics import ArmKinematics

        self.api, self.description, self.clock, self.camera = api, description, clock, camera
        self.config = config or XArmConfig()
        if not 0 < self.config.speed_scale <= 1:
            raise UserError(f"--speed-scale {self.config.speed_scale:g}: must be in (0, 1]")
        self.control_period = self.config.control_period
        self.address = address or "the xArm"
        self.kinematics = ArmKinematics(description=description)
        self.limits = ControllerLimits.of_arm(api, description.dof,
                                              np.column_stack([self.kinematics.joints.lower,
                                                               self.kinematics.joints.upper]))
        self._home = self.kinematics.fk(description.home_q)
        self._plan: JointPlan | None = None
        self._path: CartesianPath | None = None
        self._last_target: np.ndarray | None = None
        self._start = 0.0
        self._motion = MotionState(MotionStatus.IDLE)
        self._gripper = _GripperState()
        self._detector = None
        self._closed = False

    # -- connection ---------------------------------------------------------------------------------------
    def enable(self) -> None:
        """Enable the motors, servo mode, ready state, the gripper and (if fitted) the F/T sensor; a
        :class:`UserError` when the controller reports an error (it is the user's to clear, not ours)."""
        api = self.api
        _, (code, _) = api.get_err_warn_code()
        if code:
            raise UserError(f"{self.address} reports {controller_message(code)}; clear it on the controller "
                            "(or in UFACTORY Studio) and run again")
        api.clean_warn()
        for step, result in (("enable the motors", api.motion_enable(True)), ("set servo mode", api.set_mode(1)),
                             ("set the ready state", api.set_state(0))):
            if result not in (0, None):
                raise UserError(f"{self.address}: could not {step} (SDK code {result})")
        api.set_gripper_mode(0)
        api.set_gripper_enable(True)
        api.set_gripper_speed(self.config.gripper_speed)
        if self.config.ft_sensor:
            api.set_ft_sensor_enable(1)
            api.set_ft_sensor_zero()
        self._gripper.position = self._read_gripper()

    def _fault(self, ask: bool = False) -> str | None:
        """Why nothing may move now (the controller's words), or None. The real-time report carries no error
        codes: while streaming, every reply's state bits say whether there is one (then it is asked for);
        ``ask`` asks anyway (before a motion starts, when no reply has come for a while)."""
        api = self.api
        if not api.connected:
            return f"lost the connection to the xArm controller at {self.address}"
        code = int(api.error_code or 0)
        if not code and (ask or api.has_err_warn):
            _, (code, _) = api.get_err_warn_code()
        if code:
            return f"{self.address} stopped: {controller_message(code)}"
        return None

    # -- clock --------------------------------------------------------------------------------------------
    @property
    def time(self) -> float:
        return self.clock.time

    def advance(self, seconds: float) -> None:
        """Let ``seconds`` of robot time pass, streaming the active motion every control period."""
        if seconds < 0:
            raise ValueError("cannot advance by a negative time")
        remaining = float(seconds)
        while remaining > 1e-9:
            step = min(self.control_period, remaining)
            self._control_step(step)
            self.clock.advance(step)
            remaining -= step

    def _control_step(self, step: float) -> None:
        if self._motion.status is not MotionStatus.RUNNING:
            return
        why_not = self._fault()
        if why_not is not None:
            self._end(MotionStatus.FAILED, why_not)
        elif self._plan is not None:
            self._stream(step)
        else:
            self._follow_gripper()

    # -- arm ----------------------------------------------------------------------------------------------
    def joints(self) -> np.ndarray:
        """The arm's joint angles [rad] as the controller last reported them."""
        return np.asarray(self.api.angles[: self.description.dof], dtype=float)

    def tcp_pose(self) -> Pose:
        return self.kinematics.fk(self.joints())

    @property
    def home_pose(self) -> Pose:
        return self._home

    def execute(self, trajectory: Trajectory) -> None:
        """Check ``trajectory`` (the cell's checks, then the arm's limits) and start streaming it."""
        try:
            why_not = self._fault(ask=True)
            if why_not is not None:
                raise MotionRefused(f"refused: {why_not}")
            if self.config.speed_scale < 1:
                trajectory = Trajectory(trajectory.t / self.config.speed_scale, trajectory.position,
                                        trajectory.quaternion, trajectory.gripper)
            plan = plan_motion(trajectory, self.kinematics, self.joints(), self.tcp_pose(), self.config.safety)
            self.limits.check(plan, self.description.arm_joints)
        except MotionRefused as refusal:
            self._motion = MotionState(MotionStatus.FAILED, str(refusal))
            raise
        self._plan, self._path, self._start = plan, CartesianPath(plan.trajectory), self.time
        self._gripper.kind = False
        self._motion = MotionState(MotionStatus.RUNNING)

    def _stream(self, step: float) -> None:
        elapsed = self.time - self._start + step
        q, _ = self._plan.joints_at(elapsed)
        code = self.api.set_servo_angle_j(q.tolist(), is_radian=True)
        self._last_target = q
        if code != 0:
            why_not = self._fault() or f"{self.address} refused the servo command (SDK code {code})"
            self._end(MotionStatus.FAILED, why_not)
            return
        self._command_gripper(self._path.gripper_at(min(elapsed, self._plan.duration)), from_channel=True)
        tcp = self.tcp_pose()
        target = self._path.pose(min(elapsed - step, self._plan.duration))
        position_error, angle_error = tcp.distance_to(target)
        cfg = self.config
        if position_error > cfg.tracking_abort_m:
            self._end(MotionStatus.FAILED, f"tracking lost: the TCP is {position_error * 100:.1f} cm from the plan "
                                           f"at t={elapsed:.2f} s (blocked or in collision)")
        elif elapsed >= self._plan.duration:
            goal_error, goal_angle = tcp.distance_to(self._path.pose(self._plan.duration))
            if goal_error < cfg.settle_position_m and goal_angle < cfg.settle_angle_deg:
                self._end(MotionStatus.SUCCEEDED)
            elif elapsed >= self._plan.duration + cfg.settle_timeout_s:
                ok = goal_error < cfg.arrive_tolerance_m
                self._end(MotionStatus.SUCCEEDED if ok else MotionStatus.FAILED,
                          "" if ok else f"did not reach the goal: {goal_error * 100:.1f} cm away")

    def _end(self, status: MotionStatus, message: str = "") -> None:
        self._plan, self._path = None, None
        self._gripper.kind = False
        self._motion = MotionState(status, message)

    def motion(self) -> MotionState:
        return self._motion

    def stop(self) -> None:
        """Halt now: the arm holds the last target sent (at most one control period ahead of it; the joints
        the report gives are older, and sending them would pull the arm back), the fingers stay."""
        streaming = self._plan is not None
        self._plan, self._path = None, None
        self._gripper.kind = False
        if self._fault() is None:
            hold = self._last_target if streaming and self._last_target is not None else self.joints()
            self.api.set_servo_angle_j(np.asarray(hold).tolist(), is_radian=True)
        self._motion = MotionState(MotionStatus.IDLE)

    # -- gripper ------------------------------------------------------------------------------------------
    def set_gripper(self, opening: float) -> None:
        if not 0.0 <= opening <= 1.0:
            raise MotionRefused(f"refused: gripper opening must be in [0, 1], got {opening}")
        why_not = self._fault(ask=True)
        if why_not is not None:
            self._motion = MotionState(MotionStatus.FAILED, f"refused: {why_not}")
            raise MotionRefused(f"refused: {why_not}")
        if self._plan is not None:
            self.stop()
        gripper = self._gripper
        self._command_gripper(opening)
        gripper.kind, gripper.started, gripper.still = True, self.time, 0
        gripper.polled = -np.inf
        self._motion = MotionState(MotionStatus.RUNNING)

    def _command_gripper(self, opening: float, from_channel: bool = False) -> None:
        target = GRIPPER_CLOSED + float(opening) * (GRIPPER_OPEN - GRIPPER_CLOSED)
        gripper = self._gripper
        recent = self.time - gripper.sent < self.config.gripper_poll_s
        if from_channel and (abs(target - gripper.target) < 20.0 or recent):
            return          # a trajectory's gripper channel: a Modbus command per 20 pulses, 10 a second at most
        gripper.target, gripper.sent = target, self.time
        self.api.set_gripper_position(target, wait=False, speed=self.config.gripper_speed, wait_motion=False)

    def _follow_gripper(self) -> None:
        gripper, cfg = self._gripper, self.config
        if self.time - gripper.polled < cfg.gripper_poll_s:
            return
        previous, gripper.polled = gripper.position, self.time
        gripper.position = self._read_gripper()
        reached = abs(gripper.position - gripper.target) < cfg.gripper_reached
        gripper.still = gripper.still + 1 if (reached or abs(gripper.position - previous) < 2.0) else 0
        if gripper.still >= 2 or self.time - gripper.started > cfg.gripper_timeout_s:
            self._end(MotionStatus.SUCCEEDED)

    def _read_gripper(self) -> float:
        code, position = self.api.get_gripper_position()
        return float(position) if code == 0 and position is not None else self._gripper.position

    def gripper_opening(self) -> float:
        if not self._gripper.kind:
            self._gripper.position = self._read_gripper()
        opening = (self._gripper.position - GRIPPER_CLOSED) / (GRIPPER_OPEN - GRIPPER_CLOSED)
        return float(np.clip(opening, 0.0, 1.0))

    def holding(self) -> bool:
        """The fingers were sent closer than they stopped, by more than ``holding_margin``, and are not shut."""
        margin, position = self.config.holding_margin, self._read_gripper()
        return bool(self._gripper.target < position - margin and position > 2 * margin)

    # -- sensors ------------------------------------------------------------------------------------------
    def wrench(self) -> np.ndarray:
        """The F/T sensor's external wrench [N, N m] in the base frame (zeros without a sensor)."""
        if not self.config.ft_sensor:
            return np.zeros(6)
        sensor = np.asarray(self.api.ft_ext_force, dtype=float)
        flange = self.tcp_pose().rotation * self.description.tcp_offset.rotation.inv()
        return np.concatenate([flange.apply(sensor[:3]), flange.apply(sensor[3:])])

    def camera_frame(self) -> CameraFrame | None:
        """The wrist camera's newest image, posed by the TCP and the robot file's camera mount."""
        if self.camera is None:
            return None
        shot = self.camera.grab()
        if shot is None:
            return None
        return replace(shot.frame, camera_pose=self.tcp_pose() * self.description.camera_mount, time=self.time)

    def observe_markers(self) -> dict[int, MarkerObservation]:
        if self.camera is None:
            return {}
        if self._detector is None:
            from skilldsl.perception.aruco import MarkerDetector

            self._detector = MarkerDetector(marker_sizes=self.config.marker_sizes)
        frames = [frame for frame in (self.camera_frame() for _ in range(self.config.observation_frames)) if frame]
        return self._detector.observe(frames)

    def close(self) -> None:
        """Stop the arm (``set_state(4)``), disconnect, release the camera."""
        if self._closed:
            return
        self._closed = True
        try:
            if self.api.connected:
                self.api.set_state(4)
        finally:
            self.api.disconnect()
            self.kinematics.close()
            if self.camera is not None:
                self.camera.close()


@dataclass
class _GripperState:
    position: float = GRIPPER_OPEN
    target: float = GRIPPER_OPEN
    kind: bool = False          # the running motion is a gripper motion
    started: float = 0.0
    polled: float = -np.inf
    sent: float = -np.inf       # when the last command went
    still: int = 0
