"""A simulated xArm controller: the state machine, arm, gripper and F/T sensor the SDK talks to.

Transport-free: the stand-in (:mod:`skilldsl.xarm.standin`) puts it behind the SDK's TCP protocol and steps it
in wall time; the dry run (:mod:`skilldsl.xarm.simulated_api`) calls it directly in simulated time. It models
what a driver must cope with, as the SDK reports it:

* ``state`` (1 moving, 2 ready and idle, 4 stopped, as the SDK's ``state``), ``mode`` (0 position, 1 servo),
  motors enabled or not; motion commands are accepted only enabled, in mode 1, in state 1 or 2, without an
  error (else the reply's state byte says "not ready", as the real controller's does);
* controller errors (``error_code``, the SDK's ``ControllerError`` codes): a servo target outside the joint
  ranges (23) or one that would need more than the joint speed limit (24), the emergency stop (1), or any
  code injected by a test (:meth:`inject_error`); an error stops the arm (state 4) until ``clean_error``,
  ``motion_enable`` and ``set_state(0)``;
* the arm: a :class:`KinematicArm` (joints move towards the servo target at up to the joint speed limit) or a
  :class:`PyBulletArm` (the simulated cell's arm under physics, with its wrist camera and objects);
* the xArm gripper (positions 0 closed .. 850 open, speed in pulses/s) and the wrist F/T sensor (N, N m in the
  sensor frame, the flange's axes).
"""

from __future__ import annotations

import threading
from dataclasses import dataclass, field

import numpy as np

from skilldsl.geometry import Pose

#: the xArm gripper's position range [pulses]: 850 fully open
GRIPPER_OPEN, GRIPPER_CLOSED = 850.0, 0.0
#: the xArm6's joint ranges [rad] (the SDK's table for the xArm6, XCONF.Robot.JOINT_LIMITS)
XARM6_JOINT_RANGES = ((-2 * np.pi, 2 * np.pi), (-2.059488, 2.094395), (-3.92699, 0.191986), (-2 * np.pi, 2 * np.pi),
                      (-1.692969, np.pi), (-2 * np.pi, 2 * np.pi))
#: the xArm's joint speed limit [rad/s] (180 deg/s)
MAX_JOINT_SPEED = np.pi
#: error codes the controller raises itself
EMERGENCY_STOP, JOINT_LIMIT, SPEED_LIMIT = 1, 23, 24


class KinematicArm:
    """Joints that follow the servo target at up to ``max_speed`` [rad/s]; TCP by the robot file's kinematics."""

    def __init__(self, description=None, q0: np.ndarray | None = None) -> None:
        from skilldsl.sim.description import load_robot
        from skilldsl.sim.kinematics import ArmKinematics

        self.description = load_robot(description)
        self.kinematics = ArmKinematics(description=self.description)
        self.q = np.array(self.description.home_q if q0 is None else q0, dtype=float)
        self.target = self.q.copy()

    def servo(self, q: np.ndarray) -> None:
        self.target = np.asarray(q, dtype=float)

    def hold(self) -> None:
        self.target = self.q.copy()

    def step(self, dt: float, max_speed: float) -> None:
        self.q = self.q + np.clip(self.target - self.q, -max_speed * dt, max_speed * dt)

    def joints(self) -> np.ndarray:
        return self.q.copy()

    def flange_pose(self) -> Pose:
        tcp = self.kinematics.fk(self.q)
        return tcp * self.description.tcp_offset.inverse()

    def wrench_sensor(self) -> np.ndarray:
        """External force/torque in the sensor (flange) frame: nothing touches a kinematic arm."""
        return np.zeros(6)

    def close(self) -> None:
        self.kinematics.close()


class PyBulletArm:
    """The simulated cell's arm (a :class:`skilldsl.sim.PyBulletRobot`) driven by joint targets: physics,
    objects, grasps and the wrist camera as in the cell; time passes in its own clock."""

    def __init__(self, robot) -> None:
        self.robot = robot
        self.description = robot.description
        self.kinematics = robot.kinematics
        self.target = self.joints()

    def servo(self, q: np.ndarray) -> None:
        self.target = np.asarray(q, dtype=float)
        self.robot.servo(self.target)

    def hold(self) -> None:
        self.robot.stop()
        self.target = self.joints()

    def step(self, dt: float, max_speed: float) -> None:
        self.robot.advance(dt)

    def joints(self) -> np.ndarray:
        return self.robot.arm.joint_state()[0]

    def flange_pose(self) -> Pose:
        return self.robot.tcp_pose() * self.description.tcp_offset.inverse()

    def wrench_sensor(self) -> np.ndarray:
        wrench = np.asarray(self.robot.wrench(), dtype=float)       # base frame, about the flange
        inverse = self.flange_pose().rotation.inv()
        return np.concatenate([inverse.apply(wrench[:3]), inverse.apply(wrench[3:])])

    def close(self) -> None:
        self.robot.close()


@dataclass
class Gripper:
    """The xArm gripper: position and target [pulses], speed [pulses/s], enabled, its own error code."""

    position: float = GRIPPER_OPEN
    target: float = GRIPPER_OPEN
    speed: float = 1500.0
    enabled: bool = False
    mode: int = 0
    error: int = 0


@dataclass
class CommandLog:
    """What the controller was asked (for tests and the stand-in's log): register names by count."""

    counts: dict = field(default_factory=dict)
    states: list = field(default_factory=list)      # every set_state value, in order

    def note(self, name: str) -> None:
        self.counts[name] = self.counts.get(name, 0) + 1


class SimulatedController:
    """The controller of one arm (see the module docstring). Thread-safe: every method takes the lock."""

    def __init__(self, arm: KinematicArm | PyBulletArm | None = None, joint_ranges=XARM6_JOINT_RANGES,
                 max_joint_speed: float = MAX_JOINT_SPEED, ft_sensor: bool = True) -> None:
        self.arm = arm or KinematicArm()
        self.joint_ranges = np.asarray(joint_ranges, dtype=float)
        self.max_joint_speed = float(max_joint_speed)
        self.lock = threading.RLock()
        self.state, self.mode, self.enabled = 4, 0, False
        self.error_code, self.warn_code = 0, 0
        self.cmd_num = 0
        self.gripper = Gripper()
        self.ft_fitted, self.ft_enabled = ft_sensor, False
        self._ft_zero = np.zeros(6)
        self.tcp_offset = np.zeros(6)
        self.log = CommandLog()
        self.time = 0.0
        self._pybullet = isinstance(self.arm, PyBulletArm)

    # -- state machine ----------------------------------------------------------------------------------------
    @property
    def ready(self) -> bool:
        """Would a motion command be accepted now."""
        return self.enabled and self.error_code == 0 and self.state in (1, 2)

    def motion_enable(self, enable: bool) -> None:
        with self.lock:
            self.log.note("motion_enable")
            self.enabled = bool(enable)
            if not enable:
                self._halt(4)

    def set_state(self, state: int) -> bool:
        """0 resumes (to 2, ready) when enabled and without an error; 3 pauses (held as a stop); 4 stops."""
        with self.lock:
            self.log.note("set_state")
            self.log.states.append(int(state))
            if state == 0:
                if not self.enabled or self.error_code:
                    return False
                self.state = 2
                self.arm.hold()
            elif state in (3, 4):
                self._halt(4)
            else:
                return False
            return True

    def set_mode(self, mode: int) -> None:
        with self.lock:
            self.log.note("set_mode")
            self.mode = int(mode)
            self._halt(4)           # a mode change takes effect after set_state(0), as on the real controller

    def clean_error(self) -> None:
        with self.lock:
            self.log.note("clean_error")
            self.error_code = 0

    def clean_warn(self) -> None:
        with self.lock:
            self.warn_code = 0

    def inject_error(self, code: int) -> None:
        """Raise controller error ``code`` now (a collision, a servo fault...): the arm stops."""
        with self.lock:
            self.error_code = int(code)
            self._halt(4)

    def press_emergency_stop(self) -> None:
        """The red button on the controller: error 1, motors off."""
        with self.lock:
            self.inject_error(EMERGENCY_STOP)
            self.enabled = False

    def _halt(self, state: int) -> None:
        self.state = state
        self.arm.hold()

    # -- motion -----------------------------------------------------------------------------------------------
    def servo_joints(self, q) -> bool:
        """A servo target (mode 1); False when not accepted. An unsafe target raises a controller error."""
        with self.lock:
            self.log.note("servo_j")
            if not self.ready or self.mode != 1:
                return False
            q = np.asarray(q, dtype=float)[: len(self.joint_ranges)]
            if np.any(q < self.joint_ranges[:, 0] - 1e-3) or np.any(q > self.joint_ranges[:, 1] + 1e-3):
                self.inject_error(JOINT_LIMIT)
                return False
            # from the last target (the stream's continuity, whatever the arm's lag): more than 0.1 s of travel
            # at the speed limit at once is a jump, not a stream
            jump = np.max(np.abs(q - self.arm_target()))
            if jump > self.max_joint_speed * 0.1:
                self.inject_error(SPEED_LIMIT)
                return False
            self.arm.servo(q)
            self.state = 1
            return True

    def servo_cartesian(self, pose_mm_rad) -> bool:
        """A Cartesian servo target [mm, rad: x, y, z, roll, pitch, yaw] of the flange + TCP offset, by IK."""
        from scipy.spatial.transform import Rotation

        with self.lock:
            values = np.asarray(pose_mm_rad, dtype=float)
            target = Pose(values[:3] / 1000.0, Rotation.from_euler("xyz", values[3:6]).as_quat())
            flange = target * _offset_pose(self.tcp_offset).inverse()
            kinematics = self.arm.kinematics
            q, position_error, _ = kinematics.ik(flange * self.arm.description.tcp_offset, self.arm.joints())
            if position_error > 0.002:
                return False
            return self.servo_joints(q)

    def step(self, dt: float) -> None:
        """Let ``dt`` seconds pass: the arm moves, the gripper moves, the state follows."""
        with self.lock:
            self.time += dt
            self.arm.step(dt, self.max_joint_speed)
            gripper = self.gripper
            if gripper.enabled and self.error_code == 0:
                travel = gripper.speed * dt
                gripper.position += float(np.clip(gripper.target - gripper.position, -travel, travel))
            if self._pybullet:
                gripper.position = GRIPPER_CLOSED + (GRIPPER_OPEN - GRIPPER_CLOSED) * self.arm.robot.gripper_opening()
            if self.state == 1 and np.max(np.abs(self.arm.joints() - self.arm_target())) < 1e-4:
                self.state = 2

    def arm_target(self) -> np.ndarray:
        """The last servo target (the joints where the arm was told to hold)."""
        return self.arm.target

    # -- gripper, sensor --------------------------------------------------------------------------------------
    def set_gripper(self, position: float | None = None, speed: float | None = None,
                    enabled: bool | None = None, mode: int | None = None) -> None:
        with self.lock:
            gripper = self.gripper
            if enabled is not None:
                gripper.enabled = bool(enabled)
            if mode is not None:
                gripper.mode = int(mode)
            if speed is not None:
                gripper.speed = float(speed)
            if position is not None and gripper.enabled:
                gripper.target = float(np.clip(position, GRIPPER_CLOSED - 10, GRIPPER_OPEN))
                if self._pybullet:
                    opening = (gripper.target - GRIPPER_CLOSED) / (GRIPPER_OPEN - GRIPPER_CLOSED)
                    self.arm.robot.set_gripper(float(np.clip(opening, 0.0, 1.0)))

    def ft_enable(self, on: bool) -> None:
        with self.lock:
            self.ft_enabled = bool(on) and self.ft_fitted

    def ft_zero(self) -> None:
        with self.lock:
            self._ft_zero = self.arm.wrench_sensor()

    def ft_external(self) -> np.ndarray:
        """The external wrench in the sensor frame, zeroed at the last ``ft_zero`` (zero when not enabled)."""
        with self.lock:
            return self.arm.wrench_sensor() - self._ft_zero if self.ft_enabled else np.zeros(6)

    # -- reading ----------------------------------------------------------------------------------------------
    def joints(self) -> np.ndarray:
        with self.lock:
            return self.arm.joints()

    def tcp_pose_mm_rad(self) -> np.ndarray:
        """The controller's TCP pose (flange + its TCP offset) as it reports it: mm and roll, pitch, yaw [rad]."""
        with self.lock:
            pose = self.arm.flange_pose() * _offset_pose(self.tcp_offset)
        return np.concatenate([pose.position * 1000.0, pose.rotation.as_euler("xyz")])

    def close(self) -> None:
        with self.lock:
            self.arm.close()


def _offset_pose(offset_mm_rad: np.ndarray) -> Pose:
    from scipy.spatial.transform import Rotation

    values = np.asarray(offset_mm_rad, dtype=float)
    return Pose(values[:3] / 1000.0, Rotation.from_euler("xyz", values[3:6]).as_quat())
