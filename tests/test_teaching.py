import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from skilldsl.geometry import Pose
from skilldsl.robot.kinematic import KinematicRobot
from skilldsl.teaching import TeacherStyle, minimum_jerk, plan_pick, plan_place, plan_pour, record, via_point_motion

DOWN = Rotation.from_euler("x", 180, degrees=True).as_quat()


def test_minimum_jerk_law_boundary_conditions():
    tau = np.linspace(0, 1, 1001)
    s = minimum_jerk(tau)
    ds, dds = np.gradient(s, tau), np.gradient(np.gradient(s, tau), tau)
    assert s[0] == 0 and s[-1] == 1 and s[500] == pytest.approx(0.5)
    assert abs(ds[0]) < 1e-2 and abs(ds[-1]) < 1e-2
    analytic = 60 * tau - 180 * tau**2 + 120 * tau**3  # vanishes at both ends
    assert np.allclose(dds[5:-5], analytic[5:-5], atol=1e-2)
    assert np.all(np.diff(s) >= 0)


def test_via_point_motion_passes_via_points_and_rests_at_ends():
    via = [Pose([0.3, 0, 0.3], DOWN), Pose([0.4, 0.1, 0.25], DOWN), Pose([0.5, 0, 0.1], DOWN)]
    motion = via_point_motion(via, 10.0)
    assert np.allclose(motion.position[0], via[0].position) and np.allclose(motion.position[-1], via[-1].position)
    assert np.min(np.linalg.norm(motion.position - via[1].position, axis=1)) < 2e-3
    speed = np.linalg.norm(np.diff(motion.position, axis=0), axis=1) / 0.02
    assert speed[0] < 1e-3 and speed[-1] < 1e-3 and speed.max() < 0.2


def test_tremor_is_small_and_vanishes_at_the_ends():
    via = [Pose([0.3, 0, 0.3], DOWN), Pose([0.5, 0, 0.1], DOWN)]
    clean = via_point_motion(via, 8.0)
    shaky = via_point_motion(via, 8.0, tremor_m=5e-4, tremor_deg=0.3, rng=np.random.default_rng(1))
    deviation = np.linalg.norm(shaky.position - clean.position, axis=1)
    assert 1e-4 < deviation.max() < 3e-3
    assert deviation[0] < 1e-9 and deviation[-1] < 1e-9


@pytest.mark.parametrize("planner, closes", [(plan_pick, True), (plan_place, False), (plan_pour, None)])
def test_plans_end_at_goal_with_the_skill_gripper_action(planner, closes):
    rng = np.random.default_rng(3)
    style = TeacherStyle.draw(rng)
    start = Pose([0.3, -0.1, 0.3], DOWN)
    goal = Pose([0.45, 0.15, 0.08], Rotation.from_euler("xz", [180, 30], degrees=True).as_quat())
    plan = planner(start, goal, style, rng)
    assert plan.duration == pytest.approx(style.duration_s, abs=0.05)
    assert 8.0 <= plan.duration <= 16.0
    assert np.allclose(plan.position[-1], goal.position, atol=1e-9)
    if closes is True:
        assert plan.gripper[0] == 1.0 and plan.gripper[-1] == 0.0
    elif closes is False:
        assert plan.gripper[0] == 0.0 and plan.gripper[-1] == 1.0
    else:
        assert np.all(plan.gripper == 0.0)


def test_record_on_a_robot_samples_at_50_hz_and_follows_the_plan():
    rng = np.random.default_rng(4)
    robot = KinematicRobot({"start": {"position": [0.3, -0.1, 0.3], "rpy_deg": [180, 0, 0]}})
    goal = Pose([0.4, 0.1, 0.1], DOWN)
    plan = plan_pick(robot.tcp_pose(), goal, TeacherStyle.draw(rng), rng)
    demo = record(robot, plan)
    assert np.allclose(np.diff(demo.t), 0.02)
    assert demo.duration == pytest.approx(plan.duration, abs=0.6)
    assert np.linalg.norm(demo.position[-1] - goal.position) < 1e-6
    assert demo.gripper[0] == 1.0 and demo.gripper[-1] < 0.05
