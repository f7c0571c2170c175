"""The xArm controller's wire format, as the SDK (``xarm-python-sdk`` 1.18) reads and writes it.

Commands (TCP port 502) are Modbus-TCP-like frames, integers big-endian::

    request:  transaction u16 | protocol u16 (2, or 3 once the SDK has a recent firmware) | length u16
              (1 + parameters) | register u8 | parameters
    reply:    transaction u16 | protocol u16 | length u16 (2 + data) | register u8 | state u8 | data

The reply's state byte tells the SDK about the controller: 0x40 an error is present, 0x20 a warning, 0x10
not ready to move, 0x08 the command was invalid. Parameters and data are mostly little-endian float32 lists
(joint angles [rad], poses [mm, rad]). The SDK's heartbeat (protocol 1, register 0) gets no reply.

Reports are frames pushed without asking, each ``size u32 | body`` with ``size`` counting the whole frame:
the *real-time* report of port 30003 (state and mode, command count, joint angles, TCP pose, joint torques,
F/T external and raw wrench: 135 bytes) and the *normal* (30001, 145 bytes) and *rich* (30002, 587 bytes)
reports, the rich one adding the arm type, limits, temperatures, speeds, I/O, the F/T sensor, the reduced
mode. :func:`report` writes them from a :class:`Snapshot` of the controller; the byte offsets are the SDK's
(``XArm._handle_report_data``) and :data:`RICH_FIELDS` lists them.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass, field

import numpy as np

REAL_PORT, NORMAL_PORT, RICH_PORT, COMMAND_PORT = 30003, 30001, 30002, 502
STATE_ERROR, STATE_WARNING, STATE_NOT_READY, STATE_INVALID = 0x40, 0x20, 0x10, 0x08
HEADER = struct.Struct(">HHHB")


@dataclass(frozen=True)
class Request:
    transaction: int
    protocol: int
    register: int
    payload: bytes

    def floats(self, count: int, offset: int = 0) -> list[float]:
        return list(struct.unpack_from(f"<{count}f", self.payload, offset))


def split_frames(buffer: bytes) -> tuple[list[Request], bytes]:
    """The complete requests at the start of ``buffer`` and the incomplete rest."""
    requests = []
    while len(buffer) >= 6:
        length = struct.unpack_from(">H", buffer, 4)[0]
        if len(buffer) < 6 + length:
            break
        frame, buffer = buffer[:6 + length], buffer[6 + length:]
        if length >= 1:
            transaction, protocol, _, register = HEADER.unpack_from(frame)
            requests.append(Request(transaction, protocol, register, frame[7:]))
    return requests, buffer


def reply(request: Request, state: int, data: bytes = b"") -> bytes:
    """The reply frame to ``request`` with the controller's state byte and ``data``."""
    return HEADER.pack(request.transaction, request.protocol, len(data) + 2, request.register) + bytes([state]) + data


def floats(values) -> bytes:
    values = list(values)
    return struct.pack(f"<{len(values)}f", *values)


@dataclass
class Snapshot:
    """What the reports say: the controller's state at one instant (radians, mm)."""

    state: int = 4
    mode: int = 0
    cmd_num: int = 0
    joints: np.ndarray = field(default_factory=lambda: np.zeros(7))
    pose: np.ndarray = field(default_factory=lambda: np.zeros(6))           # mm, rad (roll, pitch, yaw)
    error_code: int = 0
    warn_code: int = 0
    enabled: bool = False
    axis: int = 6
    arm_type: int = 6
    ft_external: np.ndarray = field(default_factory=lambda: np.zeros(6))
    ft_enabled: bool = False
    joint_speeds: np.ndarray = field(default_factory=lambda: np.zeros(7))
    tcp_offset: np.ndarray = field(default_factory=lambda: np.zeros(6))
    count: int = 0


def _head(s: Snapshot) -> bytes:
    """state|mode, command count, 7 joint angles, the TCP pose, 7 joint torques: bytes 4-86 of every report."""
    joints = np.zeros(7)
    joints[: len(s.joints)] = s.joints
    return (bytes([(s.mode << 4) | (s.state & 0x0F)]) + struct.pack(">H", s.cmd_num) + floats(joints)
            + floats(s.pose) + floats(np.zeros(7)))


def _motor_bits(s: Snapshot) -> int:
    return (1 << s.axis) - 1 if s.enabled else 0


def report(port: int, s: Snapshot) -> bytes:
    """The report frame of ``port`` (30001, 30002 or 30003) for snapshot ``s``."""
    if port == REAL_PORT:
        body = _head(s) + floats(s.ft_external) + floats(s.ft_external)
    else:
        body = _head(s) + _normal_tail(s)
        if port == RICH_PORT:
            body += _rich_tail(s)
    frame = struct.pack(">I", 4 + len(body)) + body
    return frame


def _normal_tail(s: Snapshot) -> bytes:
    """Bytes 87-144: brakes and motors enabled (a bit per joint), error and warning, TCP offset, TCP load,
    collision and teach sensitivity, gravity direction."""
    bits = _motor_bits(s)
    return (bytes([bits, bits, s.error_code & 0xFF, s.warn_code & 0xFF]) + floats(s.tcp_offset)
            + floats([0.0, 0.0, 0.0, 0.0]) + bytes([3, 3]) + floats([0.0, 0.0, -1.0]))


def _rich_tail(s: Snapshot) -> bytes:
    """Bytes 145-586 of the rich report (the offsets of RICH_FIELDS)."""
    temperatures = bytes([30] * 7)
    speeds = floats([0.0, *np.resize(s.joint_speeds, 7)])          # TCP speed (not modelled), joints
    reduced_limits = floats(np.ravel([(-2 * np.pi, 2 * np.pi)] * 7))
    parts = [
        bytes([s.arm_type, s.axis, 0, 0, 0, 0]),                      # 145 type, axis, master, slave, motor ids
        bytes(30),                                                    # 151 (version text, unused) and a pad
        floats([1000.0, 1.0, 50000.0, 0.1, 1000.0]),                  # 181 TCP jerk, acc min/max, speed min/max
        floats([20.0, 0.01, 20.0, 0.0001, np.pi]),                    # 201 joint jerk, acc min/max, speed min/max
        floats([2.3, 2.7]),                                           # 221 rotation jerk, max acceleration
        bytes(16),                                                    # 229 servo status and codes
        temperatures,                                                 # 245 temperatures [deg C]
        speeds,                                                       # 252 TCP speed, joint speeds
        struct.pack(">I", s.count),                                   # 284 counter
        floats(np.zeros(6)),                                          # 288 world offset
        bytes([0, 0]),                                                # 312 GPIO reset on stop
        bytes([0, 1, 0]),                                             # 314 simulation robot, collision detection, tool
        floats(np.zeros(6)),                                          # 317 collision tool parameters
        struct.pack(">7H", *([4800] * 7)),                            # 341 voltages [V / 100]
        floats(np.zeros(7)),                                          # 355 currents
        bytes(34),                                                    # 383 control box GPIO
        bytes(16),                                                    # 417 GPIO of a 1300 control box
        floats(s.ft_external) + floats(s.ft_external),                # 433 F/T external, raw
        bytes([0]),                                                   # 481 identification progress
        floats(s.pose[3:6]),                                          # 482 axis-angle orientation
        bytes([0]),                                                   # 494 reduced / fence / flags
        bytes([0]),                                                   # 495 reduced mode
        struct.pack(">6h", 9999, -9999, 9999, -9999, 9999, -9999),    # 496 reduced TCP boundary [mm]
        floats([0.0, 0.0]),                                           # 508 reduced TCP, joint speeds
        reduced_limits,                                               # 516 reduced joint ranges
        bytes([0, 0]),                                                # 572 fence, collision rebound
        struct.pack(">I", 0),                                         # 574 control box alarm
        bytes([1 if s.ft_enabled else 0, 0, 0]),                      # 578 F/T enabled, monitored device
        struct.pack(">3h", 0, 0, 0),                                  # 581 device position, speed, current
    ]
    return b"".join(parts)


#: where the rich report's fields start (the SDK's offsets): checked by the stand-in's tests
RICH_FIELDS = {"state_mode": 4, "joints": 7, "pose": 35, "error": 89, "arm_type": 145, "tcp_limits": 181,
               "joint_limits": 201, "temperatures": 245, "speeds": 252, "voltages": 341, "ft_external": 433,
               "pose_aa": 482, "reduced_boundary": 496, "ft_enabled": 578, "end": 587}
