"""Skill 3's force controller holds the set contact force while wiping a flat, empty table."""

import numpy as np
import pytest

pytest.importorskip("pybullet")

from skilldsl.nodes.context import RunContext  # noqa: E402
from skilldsl.nodes.primitives import min_jerk_line  # noqa: E402
from skilldsl.robot.base import MotionStatus  # noqa: E402
from skilldsl.runtime.loop import run  # noqa: E402
from skilldsl.sim import PyBulletRobot  # noqa: E402
from skilldsl.wiping.force import ContactForceController  # noqa: E402
from skilldsl.wiping.plan import WipePlan  # noqa: E402
from skilldsl.wiping.scene import wiping_scene  # noqa: E402
from skilldsl.wiping.state import get_state  # noqa: E402
from skilldsl.wiping.tool import tcp_to_pad  # noqa: E402
from skilldsl.wiping.wipe_row import WipeRow  # noqa: E402


def test_controller_integrates_towards_the_setpoint_on_a_linear_spring():
    # analytic plant: force = K * offset (pad pressed `offset` into a spring of K N/m), one step delay
    controller, stiffness, force = ContactForceController(10.0), 2000.0, 0.0
    for _ in range(300):
        offset = controller.update(force, 0.02)
        force = stiffness * max(offset, 0.0)
    assert force == pytest.approx(10.0, abs=0.05)
    assert controller.offset == pytest.approx(10.0 / stiffness, rel=0.01)


def test_controller_refuses_a_non_positive_setpoint():
    with pytest.raises(ValueError):
        ContactForceController(0.0)


@pytest.mark.parametrize("setpoint", [10.0, 15.0])
def test_wipe_row_holds_the_force_on_a_flat_table(setpoint):
    plan = WipePlan((0.32, -0.04), (0.50, -0.04), rows=1)
    robot = PyBulletRobot(wiping_scene(plan, parts=0), seed=1)
    try:
        robot.execute(min_jerk_line(robot.tcp_pose(), plan.approach(0), 2.0))
        while robot.motion().status is MotionStatus.RUNNING:
            robot.advance(0.02)
        context = RunContext(robot)
        state = get_state(context)
        state.start_pass(plan)
        result = run(WipeRow(force=setpoint), context, max_time=20.0)
        assert result.status == "SUCCESS", result.reason
        forces = np.array([s.force for s in state.forces])
        settled = forces[len(forces) // 4:]            # after the first quarter of the stroke
        assert abs(np.mean(settled) - setpoint) < 0.05 * setpoint
        assert np.sqrt(np.mean((settled - setpoint) ** 2)) < 0.1 * setpoint
        # the pad went all the way along the row, at the table (pressed in by the sponge's compression only)
        pad = tcp_to_pad(robot.tcp_pose()).position
        assert np.linalg.norm(pad[:2] - np.array(plan.end)) < 0.01
        assert -0.015 < pad[2] < 0.0
    finally:
        robot.close()


def test_compliance_yields_to_a_push_in_the_table_plane_only():
    from skilldsl.wiping.force import InPlaneCompliance

    compliance, normal = InPlaneCompliance(deadband=15.0), np.array([0.0, 0.0, 1.0])
    assert not compliance.yields(np.array([0.0, 0.0, 80.0]), normal)    # pressing on the table is not a push
    assert not compliance.yields(np.array([9.0, 12.0, 30.0]), normal)   # 15 N in the plane: inside the deadband
    assert compliance.yields(np.array([9.0, 12.1, 0.0]), normal)
