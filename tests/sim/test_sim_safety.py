"""Safety before motion: refused trajectories raise MotionRefused with a reason, and nothing moves."""

import numpy as np
import pytest
from sim_helpers import above, line

from skilldsl.demos import Trajectory
from skilldsl.geometry import Pose
from skilldsl.robot import MotionRefused, MotionStatus


def _refused(robot, trajectory, words):
    before = robot.arm.joint_state()[0]
    with pytest.raises(MotionRefused) as refusal:
        robot.execute(trajectory)
    message = str(refusal.value)
    assert all(word in message for word in words), message
    assert robot.motion().status is MotionStatus.FAILED
    robot.advance(0.3)
    after = robot.arm.joint_state()[0]
    assert np.abs(after - before).max() < 1e-3, "a refused trajectory must not move the arm"
    return message


def test_out_of_workspace_is_refused(empty_robot):
    start = empty_robot.tcp_pose()
    under_table = start.translated([0.0, 0.0, -start.position[2] - 0.1], frame="world")
    _refused(empty_robot, line(start, under_table, 3.0), ["workspace", "t="])


def test_unreachable_pose_inside_the_box_is_refused(empty_robot):
    start = empty_robot.tcp_pose()
    far = above(0.78, 0.0, 0.6)         # inside the workspace box, beyond the arm's reach
    _refused(empty_robot, line(start, far, 6.0), ["unreachable"])


def test_too_fast_cartesian_motion_is_refused(empty_robot):
    start = empty_robot.tcp_pose()
    _refused(empty_robot, line(start, start.translated([0.3, 0.0, 0.0], frame="world"), 0.3), ["too fast", "m/s"])


def test_too_fast_for_the_joints_is_refused(empty_robot):
    # 80 deg about the tool axis in 1 s (min-jerk peak 2.6 rad/s): within the Cartesian angular limit of
    # 3 rad/s, beyond 80% of joint6's rated 3.14 rad/s
    start = empty_robot.tcp_pose()
    _refused(empty_robot, line(start, start.rotated([0, 0, 1], np.radians(80)), 1.0), ["joint6", "rad/s"])


def test_start_far_from_the_tcp_and_nan_are_refused(empty_robot):
    start = empty_robot.tcp_pose()
    elsewhere = start.translated([0.1, 0.0, 0.0], frame="world")
    _refused(empty_robot, line(elsewhere, elsewhere.translated([0, 0.05, 0], frame="world"), 2.0), ["starts"])
    good = line(start, start.translated([0, 0.05, 0], frame="world"), 2.0)
    position = good.position.copy()
    position[5, 1] = np.inf
    _refused(empty_robot, Trajectory(good.t, position, good.quaternion, good.gripper), ["non-finite"])


def test_an_accepted_trajectory_after_a_refusal_runs(empty_robot):
    start = empty_robot.tcp_pose()
    with pytest.raises(MotionRefused):
        empty_robot.execute(line(start, start.translated([0.3, 0, 0], frame="world"), 0.2))
    goal = start.translated([0.05, 0.0, 0.0], frame="world")
    empty_robot.execute(line(start, goal, 1.0))
    while empty_robot.motion().status is MotionStatus.RUNNING:
        empty_robot.advance(0.02)
    assert empty_robot.motion().status is MotionStatus.SUCCEEDED
    assert empty_robot.tcp_pose().distance_to(goal)[0] < 0.002


def test_a_blocked_motion_fails_with_tracking_lost_and_is_recorded_as_a_collision():
    from skilldsl.sim import scoring
    from skilldsl.sim.robot import PyBulletRobot
    from skilldsl.sim.scene import ObjectSpec, SceneSpec

    robot = PyBulletRobot(SceneSpec("wall", (ObjectSpec("box", "box", (0.40, -0.15)),)))
    try:
        monitor = scoring.CollisionMonitor.attach(robot)
        start = above(0.24, -0.15, 0.04)
        robot.execute(line(robot.tcp_pose(), start, 4.0))
        while robot.motion().status is MotionStatus.RUNNING:
            robot.advance(0.02)
        assert robot.motion().status is MotionStatus.SUCCEEDED and not monitor.collided
        # straight through the box's -x wall (across the finger plane: the stiff direction of the gripper)
        robot.execute(line(start, above(0.40, -0.15, 0.04), 3.0))
        while robot.motion().status is MotionStatus.RUNNING:
            robot.advance(0.02)
        state = robot.motion()
        assert state.status is MotionStatus.FAILED and "tracking lost" in state.message
        assert monitor.collided and monitor.collisions[0].other == "box"
        held = robot.tcp_pose()
        robot.advance(0.5)
        assert robot.tcp_pose().distance_to(held)[0] < 0.005, "after the abort the arm holds where it is"
    finally:
        robot.close()


def test_the_paths_single_pose_query_matches_its_batch_interpolation():
    from scipy.spatial.transform import Rotation

    from skilldsl.geometry import angle_between_deg
    from skilldsl.sim.safety import CartesianPath

    t = np.linspace(0.0, 2.0, 21)
    rotations = Rotation.from_rotvec(np.outer(t, [0.4, -0.9, 1.3]))
    trajectory = Trajectory(t + 5.0, np.column_stack([t, t ** 2, np.sin(t)]), rotations.as_quat(), np.zeros(21))
    path = CartesianPath(trajectory)
    times = np.concatenate([[-1.0, 0.0, 2.0, 3.0], np.random.default_rng(0).uniform(0.0, 2.0, 40)])
    positions, quaternions = path.positions(times), path.quaternions(times)
    for time, position, quaternion in zip(times, positions, quaternions, strict=True):
        pose = path.pose(time)
        np.testing.assert_allclose(pose.position, position, atol=1e-12)
        assert angle_between_deg(pose.quaternion, quaternion) < 1e-9


def test_the_joint_plans_servo_query_is_linear_interpolation_with_its_segments_speed():
    from skilldsl.sim.safety import JointPlan

    t = np.array([0.0, 0.04, 0.08, 0.12, 0.16])
    q = np.random.default_rng(1).normal(size=(5, 6))
    plan = JointPlan(t, q, trajectory=None, ik_error=(0.0, 0.0))
    for time in np.concatenate([[0.0, 0.04, 0.1199], np.random.default_rng(2).uniform(0.0, 0.16, 30)]):
        angles, speeds = plan.joints_at(float(time))
        expected = [np.interp(time, t, q[:, j]) for j in range(6)]
        np.testing.assert_allclose(angles, expected, atol=1e-12)
        k = min(max(int(np.searchsorted(t, time, side="right")) - 1, 0), 3)
        np.testing.assert_allclose(speeds, (q[k + 1] - q[k]) / 0.04, rtol=1e-9)
    angles, speeds = plan.joints_at(0.2)
    assert np.array_equal(angles, q[-1]) and not speeds.any()


def test_a_few_sample_query_is_scipys_slerp_and_a_sample_time_gives_the_sample_itself():
    from scipy.spatial.transform import Rotation, Slerp

    from skilldsl.sim.safety import CartesianPath

    t = np.array([0.0, 0.02, 0.05])
    rotations = Rotation.from_rotvec([[0.1, 0.2, -0.3], [0.4, -0.2, 0.1], [1.0, 0.5, 0.2]])
    trajectory = Trajectory(t, np.random.default_rng(3).normal(size=(3, 3)), rotations.as_quat(), np.ones(3))
    path = CartesianPath(trajectory)
    times = np.array([0.0, 0.013, 0.02, 0.05])             # fewer than the batch threshold: pose by pose
    expected = Slerp(t, rotations)(times).as_quat()
    signs = np.sign(np.sum(expected * path.quaternions(times), axis=1))[:, None]
    np.testing.assert_allclose(path.quaternions(times), signs * expected, atol=1e-12)
    for k, time in enumerate(t):                           # on a sample: exactly the sample (IK reuse needs it)
        pose = path.pose(float(time))
        assert np.array_equal(pose.position, trajectory.position[k])
        assert np.array_equal(pose.quaternion, Pose(trajectory.position[k], trajectory.quaternion[k]).quaternion)


def test_the_ik_answers_the_same_target_near_its_last_answer_without_solving_again():
    from skilldsl.sim.kinematics import ArmKinematics

    kinematics = ArmKinematics()
    try:
        solves = []
        solve = kinematics._solve
        kinematics._solve = lambda target, seed: solves.append(1) or solve(target, seed)
        home = kinematics.description.home_q
        sample = kinematics.fk(home + 0.05)
        target = Pose(sample.position, sample.quaternion)  # a plan makes its poses from its samples
        q, position_error, angle_error = kinematics.ik(target, home)
        assert len(solves) == 1 and position_error < 1e-4
        again = kinematics.ik(Pose(sample.position, sample.quaternion), q + 0.01)
        assert len(solves) == 1 and np.array_equal(again[0], q) and again[1:] == (position_error, angle_error)
        kinematics.ik(target, q + 0.2)                     # a seed far from the answer: solved again
        kinematics.ik(Pose(target.position + [0.001, 0.0, 0.0], target.quaternion), q)   # another target
        assert len(solves) == 3
    finally:
        kinematics.close()
