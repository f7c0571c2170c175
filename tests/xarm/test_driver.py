"""The xArm driver behind the Robot interface: on the dry run's simulated controller, and through the real SDK
against the controller stand-in (connect, enable, a task file, the emergency stop, a controller error, a
dropped connection, Ctrl-C and SIGTERM)."""

from __future__ import annotations

import contextlib
import io
import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest
from xarm_standins import AWAY_FROM_HOME

from skilldsl.cli import main
from skilldsl.errors import UserError
from skilldsl.robot.base import MotionRefused
from skilldsl.sim.description import load_robot
from skilldsl.xarm.clock import WallClock
from skilldsl.xarm.connect import make_xarm

sys.path.insert(0, str(Path(__file__).parents[1]))
from robot_contract import check_robot_contract  # noqa: E402

MOVES = """task standin_moves

tree {
    sequence memory {
        gripper close
        home
        gripper open
    }
}
"""
REPO = Path(__file__).parents[2]


@pytest.fixture
def moves(tmp_path) -> Path:
    path = tmp_path / "moves.task"
    path.write_text(MOVES)
    return path


def test_the_dry_run_meets_the_robot_contract():
    robot = make_xarm(dry_run=True)
    try:
        check_robot_contract(robot, position_tol=2e-3, angle_tol_deg=0.6)
        assert robot.address == "the simulated xArm (dry run)"
    finally:
        robot.close()


def test_the_driver_meets_the_robot_contract_through_the_sdk(standin):
    robot = make_xarm(address=standin.address)
    try:
        check_robot_contract(robot, position_tol=2e-3, angle_tol_deg=0.6)
        sent = standin.controller.log.counts
        assert sent["servo_j"] > 100 and sent.get("unmodelled", 0) == 0
    finally:
        robot.close()
    assert standin.controller.log.states[-1] == 4          # closing stops the arm


def _run(task, *arguments) -> tuple[int, dict]:
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        code = main(["run", str(task), "--robot", "xarm", *arguments, "--json"])
    return code, json.loads(out.getvalue())


def test_a_task_file_runs_on_the_arm(standin, moves):
    code, result = _run(moves, "--address", standin.address)
    assert code == 0 and result["status"] == "SUCCESS"
    home = load_robot("xarm6").home_q
    assert np.abs(standin.controller.joints() - home).max() < 0.01
    assert standin.controller.gripper.position > 840             # opened again at the end
    assert standin.controller.log.states[-1] == 4


@pytest.mark.parametrize(("fault", "message"), [
    (lambda s: s.controller.press_emergency_stop(), "controller error 1: The Emergency Stop Button on the xArm "
                                                    "Controller is pushed in to stop"),
    (lambda s: s.controller.inject_error(31), "controller error 31: Collision Caused Abnormal Current"),
    (lambda s: s.drop_connections(), "lost the connection to the xArm controller at"),
])
def test_a_fault_mid_motion_fails_the_running_skill_with_the_controllers_words(standin, moves, fault, message):
    started = threading.Event()

    def strike():
        deadline = time.monotonic() + 20
        while standin.controller.log.counts.get("servo_j", 0) < 20 and time.monotonic() < deadline:
            time.sleep(0.01)
        fault(standin)
        started.set()

    threading.Thread(target=strike, daemon=True).start()
    code, result = _run(moves, "--address", standin.address, "--speed-scale", "0.25")
    assert started.is_set() and code == 1
    failed = [o for o in result["outcomes"] if o["status"] == "FAILURE"]
    assert failed and failed[0]["node"].endswith("home") and message in failed[0]["message"]
    assert np.abs(standin.controller.joints() - load_robot("xarm6").home_q).max() > 0.005   # stopped short


@pytest.mark.parametrize(("sig", "exit_code"), [(signal.SIGTERM, 143), (signal.SIGINT, 130)])
def test_ctrl_c_and_sigterm_stop_the_arm_before_exiting(standin, moves, sig, exit_code, ctrl_c_delivered):
    process = subprocess.Popen([sys.executable, "-m", "skilldsl.cli", "run", str(moves), "--robot", "xarm",
                                "--address", standin.address, "--speed-scale", "0.04"], cwd=REPO,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 60
        while (standin.controller.log.counts.get("servo_j", 0) < 150 and time.monotonic() < deadline
               and process.poll() is None):       # 1.5 s into a `home` slowed down to 12.5 s
            time.sleep(0.02)
        assert process.poll() is None, process.communicate()
        process.send_signal(sig)
        _, err = process.communicate(timeout=30)
    finally:
        process.kill()
    assert process.returncode == exit_code, err
    assert "robot stopped" in err
    assert standin.controller.log.states[-1] == 4                # set_state(4): stopped
    still = standin.controller.joints()
    time.sleep(0.2)
    assert np.abs(standin.controller.joints() - still).max() < 1e-6
    assert np.abs(still - AWAY_FROM_HOME).max() > 1e-3           # it had moved, and stopped on the way


def test_an_arm_in_error_is_refused_at_enable_and_a_fault_refuses_later_motions(standin):
    standin.controller.inject_error(22)
    with pytest.raises(UserError, match="reports controller error 22: Self-Collision Error; clear it"):
        make_xarm(address=standin.address)
    standin.controller.clean_error()
    robot = make_xarm(address=standin.address)
    try:
        standin.controller.inject_error(35)
        robot.advance(0.05)
        with pytest.raises(MotionRefused, match="controller error 35: Safety Boundary Limit"):
            robot.set_gripper(0.5)
    finally:
        robot.close()


def test_the_command_line_checks_the_xarm_options(moves, capsys):
    assert main(["run", str(moves), "--robot", "xarm"]) == 2
    assert "--robot xarm needs --address IP (the controller's), or --dry-run" in capsys.readouterr().err
    assert main(["run", str(moves), "--address", "127.0.0.1"]) == 2
    assert "--address: options of --robot xarm" in capsys.readouterr().err
    assert main(["run", str(moves), "--robot", "xarm", "--address", "127.0.0.1", "--camera", "c.yaml"]) == 2
    assert "needs both --camera FILE" in capsys.readouterr().err


def test_a_missing_sdk_names_the_extra(monkeypatch):
    from skilldsl.xarm import sdk

    monkeypatch.setattr(sdk, "sdk_module", lambda name: None)
    with pytest.raises(UserError, match=r"pip install 'skilldsl\[xarm\]'"):
        sdk.connect("127.0.0.1")


def test_a_dry_run_runs_a_task_with_perception_in_the_simulated_cell(tmp_path):
    task = tmp_path / "look.task"
    task.write_text("task look_home\n\nmarker box = 2\n\ntree {\n    sequence memory {\n        look\n"
                    "        condition marker_visible(box)\n        home\n    }\n}\n")
    code, result = _run(task, "--dry-run", "--scene", str(REPO / "tasks/scenes/scenario1.yaml"))
    assert code == 0 and result["status"] == "SUCCESS"


def test_the_wall_clock_keeps_the_rate_and_does_not_rush_after_a_stall():
    now = [100.0]
    slept = []

    def sleep(seconds):
        slept.append(seconds)
        now[0] += seconds

    clock = WallClock(max_lag_s=0.05, now=lambda: now[0], sleep=sleep)
    clock.advance(0.01)
    assert slept == [pytest.approx(0.01)] and clock.time == pytest.approx(0.01)
    now[0] += 0.5                                    # a half-second stall between two ticks
    clock.advance(0.01)
    assert clock.stalls == 1 and len(slept) == 1     # no sleep, no catching up...
    clock.advance(0.01)
    assert slept[-1] == pytest.approx(0.01)          # ...and the rate goes on from there
    assert clock.time == pytest.approx(0.03)


def test_the_arms_own_limits_refuse_a_plan_before_anything_is_sent():
    from skilldsl.demos import Trajectory
    from skilldsl.sim.safety import JointPlan
    from skilldsl.xarm.controller import XARM6_JOINT_RANGES
    from skilldsl.xarm.limits import ControllerLimits

    t = np.linspace(0.0, 1.0, 11)
    q = np.tile(AWAY_FROM_HOME, (11, 1))
    q[:, 2] = np.linspace(-1.8, 0.25, 11)           # joint 3 past its 0.19 rad
    path = Trajectory(t, np.tile([0.4, 0.0, 0.3], (11, 1)), np.tile([1.0, 0, 0, 0], (11, 1)), np.ones(11))
    names = load_robot("xarm6").arm_joints
    limits = ControllerLimits(np.array(XARM6_JOINT_RANGES))
    with pytest.raises(MotionRefused, match=r"refused by the SDK's limits: joint3 would reach 14\.3 deg at t=1\.00 s"):
        limits.check(JointPlan(t, q, path, (0.0, 0.0)), names)
    q[:, 2] = np.linspace(-1.8, -1.3, 11)
    fast = Trajectory(t, np.column_stack([np.linspace(0.3, 0.5, 11), np.zeros(11), np.full(11, 0.3)]),
                      np.tile([1.0, 0, 0, 0], (11, 1)), np.ones(11))
    limits.check(JointPlan(t, q, fast, (0.0, 0.0)), names)             # 0.2 m/s: allowed by the SDK
    reduced = ControllerLimits(np.array(XARM6_JOINT_RANGES), max_tcp_speed=0.1, source="the controller's reduced mode")
    with pytest.raises(MotionRefused, match="refused by the controller's reduced mode: TCP speed 0.20 m/s"):
        reduced.check(JointPlan(t, q, fast, (0.0, 0.0)), names)


def test_the_standin_runs_as_a_command(tmp_path):
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    address = f"127.0.{(os.getpid() % 200) + 20}.250"
    process = subprocess.run([sys.executable, "-m", "skilldsl.xarm.standin", "--address", address, "--seconds",
                              "0.5"], cwd=REPO, env=env, capture_output=True, text=True, timeout=60)
    assert process.returncode == 0, process.stderr
    assert f"xArm stand-in (a test double) on {address}" in process.stdout


def test_the_ft_sensors_reading_is_turned_from_the_flange_into_the_base_frame(monkeypatch):
    from skilldsl.xarm.clock import SimulatedClock
    from skilldsl.xarm.controller import KinematicArm, SimulatedController
    from skilldsl.xarm.driver import XArmConfig, XArmRobot
    from skilldsl.xarm.simulated_api import SimulatedXArmAPI

    controller = SimulatedController(KinematicArm())
    description = load_robot("xarm6")
    robot = XArmRobot(SimulatedXArmAPI(controller), description, SimulatedClock(controller.step),
                      config=XArmConfig(ft_sensor=True))
    try:
        robot.enable()
        # 5 N along the sensor's z and 0.2 N m about its x, in the flange's axes
        monkeypatch.setattr(controller, "ft_external", lambda: np.array([0.0, 0.0, 5.0, 0.2, 0.0, 0.0]))
        flange = robot.tcp_pose().rotation          # the xArm6's TCP offset does not turn: the flange's axes
        expected = np.concatenate([flange.apply([0.0, 0.0, 5.0]), flange.apply([0.2, 0.0, 0.0])])
        assert np.allclose(robot.wrench(), expected)
        assert robot.wrench()[2] == pytest.approx(-5.0, abs=0.01)     # at home the flange's z points down
        assert controller.ft_enabled
    finally:
        robot.close()


def test_a_signal_during_an_sdk_call_is_not_swallowed_by_the_sdks_bare_excepts(ctrl_c_delivered):
    from skilldsl.xarm.sdk import SignalSafe

    class SwallowingSDK:              # the SDK waits for replies like this
        def get_state(self):
            try:
                os.kill(os.getpid(), signal.SIGINT)
                time.sleep(0.2)
            except:  # noqa: E722 - the SDK's own style, swallowing KeyboardInterrupt
                return 3, None
            return 0, 2

    assert SwallowingSDK().get_state() == (3, None)          # unshielded: Ctrl-C is lost
    with pytest.raises(KeyboardInterrupt):
        SignalSafe(SwallowingSDK()).get_state()               # shielded: the call ends, then Ctrl-C is raised
