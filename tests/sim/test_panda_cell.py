"""The cell on the Franka Panda (skilldsl/robots/panda.yaml): seven arm joints, prismatic fingers that close
towards lower joint values, and its F/T torques about the robot file's torque point."""

import numpy as np
import pybullet as p
import pytest
from sim_helpers import above, line, move_to, run

from skilldsl.robot import MotionRefused, MotionStatus
from skilldsl.sim.description import load_robot
from skilldsl.sim.kinematics import ArmKinematics
from skilldsl.sim.robot import PyBulletRobot, RobotConfig

PANDA = load_robot("panda")


@pytest.fixture
def panda():
    robot = PyBulletRobot(seed=0, arm="panda",
                          config=RobotConfig.for_arm(PANDA, force_noise=0.0, torque_noise=0.0))
    yield robot
    robot.close()


def test_the_panda_starts_at_the_xarm6s_home_tcp_pose_so_skills_taught_there_start_where_they_were_taught():
    kinematics = {name: ArmKinematics(description=load_robot(name)) for name in ("xarm6", "panda")}
    try:
        xarm, panda = (kinematics[name].fk(load_robot(name).home_q) for name in ("xarm6", "panda"))
    finally:
        for k in kinematics.values():
            k.close()
    distance, angle = panda.distance_to(xarm)
    assert distance < 1e-4 and angle < 0.01


def test_gripper_opening_and_gap_follow_the_fingers_that_close_towards_lower_values(panda):
    assert PANDA.gripper_closed < PANDA.gripper_open
    assert panda.gripper_opening() > 0.95
    _, _, grip = panda.arm.joint_state()
    assert PANDA.gripper_gap(grip) == pytest.approx(2 * grip)       # two fingers, each at ``grip`` [m]
    panda.set_gripper(0.0)
    assert run(panda).status is MotionStatus.SUCCEEDED
    assert panda.gripper_opening() < 0.05
    assert not panda.holding(), "closed on nothing: nothing is held"
    panda.set_gripper(0.5)
    assert run(panda).status is MotionStatus.SUCCEEDED
    assert panda.gripper_opening() == pytest.approx(0.5, abs=0.05)


def test_plans_have_a_column_per_arm_joint_and_a_joint_speed_refusal_names_the_panda_joint(panda):
    start = panda.tcp_pose()
    plan_goal = start.translated([0.03, 0.0, -0.05], frame="world")
    panda.execute(line(start, plan_goal, 1.5))
    assert panda._plan.q.shape[1] == 7
    assert run(panda).status is MotionStatus.SUCCEEDED
    assert panda.tcp_pose().distance_to(plan_goal)[0] < 0.002
    # 90 deg about the tool axis in 1.2 s (min-jerk peak 2.45 rad/s): within the Cartesian limit of 3 rad/s,
    # beyond 80% of the wrist's rated 2.61 rad/s
    start = panda.tcp_pose()
    with pytest.raises(MotionRefused, match="panda_joint7"):
        panda.execute(line(start, start.rotated([0, 0, 1], np.radians(90)), 1.2))


def test_wrench_is_about_zero_at_rest_in_several_orientations(panda):
    start = above(0.40, 0.0, 0.30)
    for pose in (start, start.rotated([0, 1, 0], np.radians(30)), start.rotated([1, 0, 0], np.radians(-30))):
        assert move_to(panda, pose, 2.0).status is MotionStatus.SUCCEEDED
        panda.advance(0.3)
        wrench = panda.wrench()
        # uncompensated, the hand's 1.01 kg would read 9.9 N
        assert np.linalg.norm(wrench[:3]) < 0.3, wrench
        assert np.linalg.norm(wrench[3:]) < 0.05, wrench


def test_a_known_external_force_is_read_back_with_its_torque_about_the_torque_point(panda):
    force = np.array([3.0, -2.0, -10.0])
    arm, client = panda.arm, panda.world.client
    applied = []

    def push(robot) -> None:      # PyBullet clears external forces after each step: apply before every one
        applied.append(p.getLinkState(arm.body, arm.joints.flange_link, physicsClientId=client)[0])
        p.applyExternalForce(arm.body, arm.joints.flange_link, force.tolist(), applied[-1], p.WORLD_FRAME,
                             physicsClientId=client)

    panda.add_step_callback(push, every="physics")
    panda.advance(1.0)
    wrench = panda.wrench()
    point = (panda.tcp_pose() * PANDA.torque_point).position     # 16 cm behind the TCP
    np.testing.assert_allclose(wrench[:3], force, atol=0.3)
    np.testing.assert_allclose(wrench[3:], np.cross(np.asarray(applied[-1]) - point, force), atol=0.05)
    assert np.linalg.norm(point - panda.tcp_pose().position) == pytest.approx(0.16)
