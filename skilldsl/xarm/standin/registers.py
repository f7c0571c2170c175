"""The stand-in's answers to the SDK's commands: register by register, onto a :class:`SimulatedController`.

The registers are the SDK's (``XCONF.UxbusReg``); what each carries is what the SDK's ``UxbusCmd`` sends and
expects back. Registers the stand-in does not model are answered with the "invalid" state bit, and counted
(``CommandLog``), so that a driver relying on one is noticed in a test rather than silently served.
"""

from __future__ import annotations

import struct
from collections.abc import Callable

import numpy as np

from skilldsl.xarm.controller import SimulatedController
from skilldsl.xarm.standin.protocol import (
    STATE_ERROR,
    STATE_INVALID,
    STATE_NOT_READY,
    STATE_WARNING,
    Request,
    floats,
    reply,
)

VERSION = "6,6,XF1300SIM0001,AC1300SIM0001,v2.5.0"     # axis, type, arm serial, box serial, firmware
ROBOT_SN, BOX_SN = "XF1300SIM0001", "AC1300SIM0001"
#: the tool's RS-485 bus: the host id the SDK addresses, the gripper's id, the baud rate index (2 Mbaud)
RS485_HOST, GRIPPER_ID, BAUD_INDEX = 9, 8, 11
#: the xArm gripper's Modbus registers (the SDK's ServoConf)
GRIPPER_ENABLE, GRIPPER_MODE, GRIPPER_SPEED, GRIPPER_TARGET, GRIPPER_POSITION = 0x0100, 0x0101, 0x0303, 0x0700, 0x0702
GRIPPER_ERROR, GRIPPER_RESET, GRIPPER_STATUS = 0x000F, 0x0109, 0x0000


class Registers:
    """Answers one request at a time (the caller serialises them); see the module docstring."""

    def __init__(self, controller: SimulatedController) -> None:
        self.controller = controller
        c = controller
        self._handlers: dict[int, Callable[[Request], bytes | None]] = {
            1: lambda r: _text(VERSION, 40),
            2: lambda r: _text(f"{ROBOT_SN}\0{BOX_SN}", 40),
            11: lambda r: c.motion_enable(bool(r.payload[1])),
            12: lambda r: None if c.set_state(r.payload[0]) else STATE_INVALID,
            13: lambda r: bytes([c.state]),
            14: lambda r: struct.pack(">H", c.cmd_num),
            15: lambda r: bytes([c.error_code & 0xFF, c.warn_code & 0xFF]),
            16: lambda r: c.clean_error(),
            17: lambda r: c.clean_warn(),
            19: lambda r: c.set_mode(r.payload[0]),
            29: self._servo_joints,
            30: self._servo_cartesian,
            35: lambda r: _set_tcp_offset(c, r.floats(6)),
            41: lambda r: floats(c.tcp_pose_mm_rad()),
            42: self._joints,
            123: lambda r: None,                     # tool Modbus timeout
            124: self._rs485,
            127: lambda r: None,                     # tool register write (the baud rate is already right)
            128: self._tool_register,
            200: lambda r: floats(c.ft_external()),
            201: lambda r: c.ft_enable(bool(r.payload[0])),
            203: lambda r: bytes([0]),
            206: lambda r: c.ft_zero(),
            253: lambda r: None,                     # feedback check
            254: lambda r: None,                     # feedback type
        }

    def answer(self, request: Request) -> bytes:
        """The reply frame to ``request``."""
        c = self.controller
        handler = self._handlers.get(request.register)
        c.log.note(f"register {request.register}")
        if handler is None:
            c.log.note("unmodelled")
            return reply(request, self._state_bits() | STATE_INVALID)
        try:
            result = handler(request)
        except (IndexError, struct.error):             # a frame too short for its register
            return reply(request, self._state_bits() | STATE_INVALID)
        if isinstance(result, int):                    # a handler's own state bit
            return reply(request, self._state_bits() | result)
        return reply(request, self._state_bits(), result or b"")

    def _state_bits(self) -> int:
        c = self.controller
        bits = STATE_ERROR if c.error_code else 0
        bits |= STATE_WARNING if c.warn_code else 0
        return bits | (0 if c.ready else STATE_NOT_READY)

    def _servo_joints(self, request: Request):
        angles = request.floats(7)[: len(self.controller.joint_ranges)]
        return self._motion_reply(self.controller.servo_joints(angles))

    def _servo_cartesian(self, request: Request):
        return self._motion_reply(self.controller.servo_cartesian(request.floats(6)))

    def _motion_reply(self, accepted: bool):
        """Nothing more when accepted, or refused for an error or not being ready (the state bits say it, and
        the SDK reads the error bit only when the invalid one is clear); the invalid bit otherwise."""
        c = self.controller
        return None if accepted or c.error_code or not c.ready else STATE_INVALID

    def _joints(self, request: Request) -> bytes:
        joints = np.zeros(7)
        q = self.controller.joints()
        joints[: len(q)] = q
        count = (request.payload[0] & 0x0F) if request.payload else 1
        return floats(joints) + floats(np.zeros(7 * (count - 1)))     # positions, then zero speeds/efforts

    def _tool_register(self, request: Request) -> bytes:
        _, address = struct.unpack_from(">BH", request.payload)
        return struct.pack(">i", BAUD_INDEX if address == 0x0A0B else 0)

    def _rs485(self, request: Request) -> bytes | int:
        """A Modbus RTU frame for the tool's bus: ``host | device | function | ...``; the gripper answers."""
        host, device, function = request.payload[:3]
        if device != GRIPPER_ID:
            return STATE_INVALID
        c, gripper = self.controller, self.controller.gripper
        if function == 0x10:                          # write registers: address, count, bytes, values
            address, count, _ = struct.unpack_from(">HHB", request.payload, 3)
            values = request.payload[8:8 + 2 * count]
            if address == GRIPPER_TARGET:
                c.set_gripper(position=struct.unpack(">i", values[:4])[0])
            elif address == GRIPPER_ENABLE:
                c.set_gripper(enabled=bool(struct.unpack(">H", values[:2])[0]))
            elif address == GRIPPER_MODE:
                c.set_gripper(mode=struct.unpack(">H", values[:2])[0])
            elif address == GRIPPER_SPEED:
                c.set_gripper(speed=struct.unpack(">H", values[:2])[0])
            elif address == GRIPPER_RESET:
                gripper.error = 0
            return bytes([host, device, function]) + struct.pack(">HH", address, count)
        if function == 0x03:                          # read registers: address, count
            address, count = struct.unpack_from(">HH", request.payload, 3)
            if address == GRIPPER_POSITION:
                value = struct.pack(">i", int(round(gripper.position)))
            elif address == GRIPPER_ERROR:
                value = struct.pack(">H", gripper.error)
            elif address == GRIPPER_STATUS:
                value = struct.pack(">H", 0)
            else:
                value = bytes(2 * count)
            return bytes([host, device, function, len(value)]) + value
        return STATE_INVALID


def _text(text: str, size: int) -> bytes:
    return text.encode("ascii")[:size].ljust(size, b"\0")


def _set_tcp_offset(controller: SimulatedController, values) -> None:
    with controller.lock:
        controller.tcp_offset = np.asarray(values, dtype=float)
