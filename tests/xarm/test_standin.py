"""The stand-in speaks the SDK's protocol: the real SDK connects, reads its reports and drives it."""

from __future__ import annotations

import time

import numpy as np

from skilldsl.xarm.sdk import connect
from skilldsl.xarm.standin.protocol import RICH_FIELDS, RICH_PORT, Snapshot, report, split_frames


def _wait(condition, timeout=3.0):
    deadline = time.monotonic() + timeout
    while not condition() and time.monotonic() < deadline:
        time.sleep(0.02)
    return condition()


def test_command_frames_split_where_the_length_says():
    frame = bytes([0, 7, 0, 2, 0, 2, 13, 0])           # transaction 7, protocol 2, length 2: register 13, one byte
    requests, rest = split_frames(frame + frame[:5])
    assert [(r.transaction, r.register, r.payload) for r in requests] == [(7, 13, b"\x00")] and rest == frame[:5]


def test_the_rich_report_has_the_sdks_layout():
    body = report(RICH_PORT, Snapshot(state=2, mode=1, joints=np.arange(7) / 10, error_code=31))
    assert len(body) == RICH_FIELDS["end"] and int.from_bytes(body[:4], "big") == len(body)
    assert body[RICH_FIELDS["state_mode"]] == (1 << 4) | 2 and body[RICH_FIELDS["error"]] == 31
    assert np.allclose(np.frombuffer(body[7:35], "<f4"), np.arange(7) / 10)


def test_the_real_sdk_connects_enables_servos_and_reads_back(standin):
    api = connect(standin.address)
    try:
        assert (api.axis, api.device_type, api.version_number) == (6, 6, (2, 5, 0))
        assert [api.motion_enable(True), api.set_mode(1), api.set_state(0)] == [0, 0, 0]
        assert _wait(lambda: api.state == 2 and api.mode == 1)
        q = np.array(api.angles[:6])
        assert np.allclose(q, standin.controller.joints(), atol=1e-6)
        for _ in range(30):                                  # a 0.06 rad turn of joint 1, streamed at 100 Hz
            q[0] += 0.002
            assert api.set_servo_angle_j(q.tolist(), is_radian=True) == 0
            time.sleep(0.01)
        assert _wait(lambda: abs(api.angles[0] - q[0]) < 1e-4)
        code, angles = api.get_servo_angle(is_radian=True)
        assert code == 0 and abs(angles[0] - q[0]) < 1e-4
        # the gripper over the tool's RS-485 bus, as the SDK addresses it
        assert [api.set_gripper_mode(0), api.set_gripper_enable(True), api.set_gripper_speed(2000)] == [0, 0, 0]
        assert api.set_gripper_position(300, wait=False, wait_motion=False) == 0
        assert _wait(lambda: api.get_gripper_position() == (0, 300))
        # a controller error reaches the SDK through the real-time report's state and the replies' state bits
        standin.controller.inject_error(22)
        assert _wait(lambda: api.state == 4)
        assert api.set_servo_angle_j(q.tolist(), is_radian=True) != 0 and api.has_err_warn
        assert api.get_err_warn_code() == (0, [22, 0])
        assert standin.controller.log.counts.get("unmodelled", 0) == 0
    finally:
        api.disconnect()


def test_the_rich_report_reaches_the_sdk(standin):
    from xarm.wrapper import XArmAPI

    api = XArmAPI(standin.address, is_radian=True, report_type="rich")
    try:
        standin.controller.inject_error(31)
        assert _wait(lambda: api.error_code == 31)
        assert np.allclose(api.angles[:6], standin.controller.joints(), atol=1e-6)
        assert np.allclose(api.position[:3], standin.controller.tcp_pose_mm_rad()[:3], atol=1e-3)
        assert api.temperatures == [30] * 7 and api.joint_speed_limit[1] == np.float32(np.pi)
    finally:
        api.disconnect()


def test_a_servo_jump_is_a_controller_error_and_the_sdk_keeps_joints_in_range(standin):
    api = connect(standin.address)
    try:
        api.motion_enable(True), api.set_mode(1), api.set_state(0)
        # the SDK's angles are its last report: wait for the first one rather than read its initial zeros
        assert _wait(lambda: np.allclose(api.angles[:6], standin.controller.joints(), atol=1e-6))
        q = np.array(api.angles[:6])
        assert api.set_servo_angle_j((q + [0.5, 0, 0, 0, 0, 0]).tolist(), is_radian=True) != 0
        assert api.get_err_warn_code() == (0, [24, 0])          # "Speed Exceeds Limit"
        api.clean_error(), api.motion_enable(True), api.set_state(0)
        assert _wait(lambda: api.state == 2) and api.get_err_warn_code() == (0, [0, 0])
        sent = standin.controller.log.counts["servo_j"]
        q[2] = 0.3                                             # joint 3 above its 0.19 rad limit
        assert api.set_servo_angle_j(q.tolist(), is_radian=True) != 0
        assert standin.controller.log.counts["servo_j"] == sent        # the SDK's own range check: not sent
        # had it been sent, the controller would have faulted
        standin.controller.servo_joints(q)
        assert api.get_err_warn_code() == (0, [23, 0])
    finally:
        api.disconnect()
