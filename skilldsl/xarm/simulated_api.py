"""The part of the SDK's ``XArmAPI`` the driver uses, answered by a :class:`SimulatedController` in process.

``--dry-run`` puts it under the real driver (:class:`skilldsl.xarm.driver.XArmRobot`) with the simulated
cell's arm (:class:`skilldsl.xarm.controller.PyBulletArm`) and a :class:`skilldsl.xarm.clock.SimulatedClock`:
every check, plan, servo command and gripper command of a run goes through the driver's code exactly as it
would to a real arm, and nothing leaves the process. Return codes follow the SDK's (0 done, 1 the controller
has an error, 9 not ready).
"""

from __future__ import annotations

import numpy as np

from skilldsl.xarm.controller import SimulatedController

ERR_CODE, NOT_READY, NOT_CONNECTED = 1, 9, -1


class SimulatedXArmAPI:
    """An ``XArmAPI`` (radians) look-alike over ``controller``; ``axis`` and ``device_type`` of an xArm6."""

    axis, device_type, is_reduced_mode = 6, 6, 0

    def __init__(self, controller: SimulatedController) -> None:
        self.controller = controller
        self.connected = True

    # -- state ------------------------------------------------------------------------------------------
    @property
    def error_code(self) -> int:
        return self.controller.error_code

    @property
    def warn_code(self) -> int:
        return self.controller.warn_code

    @property
    def state(self) -> int:
        return self.controller.state

    @property
    def mode(self) -> int:
        return self.controller.mode

    @property
    def angles(self) -> list[float]:
        return [*self.controller.joints().tolist(), 0.0][:7]

    @property
    def has_err_warn(self) -> bool:
        return bool(self.controller.error_code or self.controller.warn_code)

    def get_err_warn_code(self):
        return 0, [self.controller.error_code, self.controller.warn_code]

    def _code(self) -> int:
        if not self.connected:
            return NOT_CONNECTED
        return ERR_CODE if self.controller.error_code else 0

    def motion_enable(self, enable=True):
        self.controller.motion_enable(enable)
        return self._code()

    def set_mode(self, mode=0):
        self.controller.set_mode(mode)
        return self._code()

    def set_state(self, state=0):
        self.controller.set_state(state)
        return self._code()

    def clean_error(self):
        self.controller.clean_error()
        return 0

    def clean_warn(self):
        self.controller.clean_warn()
        return 0

    def emergency_stop(self):
        self.controller.set_state(4)

    def disconnect(self):
        self.connected = False

    # -- motion -----------------------------------------------------------------------------------------
    def set_servo_angle_j(self, angles, is_radian=True, **_):
        if not is_radian:
            angles = np.radians(angles)
        if not self.connected:
            return NOT_CONNECTED
        return 0 if self.controller.servo_joints(angles) else (self._code() or NOT_READY)

    # -- gripper and sensor -----------------------------------------------------------------------------
    def set_gripper_mode(self, mode, **_):
        self.controller.set_gripper(mode=mode)
        return 0

    def set_gripper_enable(self, enable, **_):
        self.controller.set_gripper(enabled=enable)
        return 0

    def set_gripper_speed(self, speed, **_):
        self.controller.set_gripper(speed=speed)
        return 0

    def set_gripper_position(self, pos, wait=False, speed=None, **_):
        self.controller.set_gripper(position=pos, speed=speed)
        return self._code()

    def get_gripper_position(self, **_):
        return 0, self.controller.gripper.position

    def set_ft_sensor_enable(self, on_off):
        self.controller.ft_enable(bool(on_off))
        return 0

    def set_ft_sensor_zero(self):
        self.controller.ft_zero()
        return 0

    @property
    def ft_ext_force(self) -> list[float]:
        return self.controller.ft_external().tolist()
