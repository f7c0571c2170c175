"""Grasping, releasing and pouring with the simulated gripper, scored from ground truth; the grasp on both
shipped arms (the xArm6's revolute gripper closes towards higher joint values, the Panda's prismatic fingers
towards lower ones)."""

import numpy as np
import pytest
from sim_helpers import above, move_to, run

from skilldsl.geometry import Pose
from skilldsl.robot import MotionStatus
from skilldsl.sim import scoring
from skilldsl.sim.objects import CUP
from skilldsl.sim.robot import PyBulletRobot
from skilldsl.sim.scene import ObjectSpec, SceneSpec

CUP_XY = (0.40, 0.10)
GRASP_Z = 0.055      # TCP height that puts the finger pads around the upper half of the 9 cm cup


def _cup_robot(particles: int, box_xy=None, arm: str = "xarm6") -> PyBulletRobot:
    objects = [ObjectSpec("cup", "cup", CUP_XY, 0.0, 1, particles)]
    if box_xy is not None:
        objects.append(ObjectSpec("box", "box", box_xy, 0.0, 2))
    return PyBulletRobot(SceneSpec("cup", tuple(objects)), seed=0, arm=arm)


def _grasp_and_lift(robot, lift_z: float = 0.20) -> None:
    assert move_to(robot, above(*CUP_XY, 0.20), 2.0).status is MotionStatus.SUCCEEDED
    assert move_to(robot, above(*CUP_XY, GRASP_Z), 2.0).status is MotionStatus.SUCCEEDED
    robot.set_gripper(0.0)
    assert run(robot).status is MotionStatus.SUCCEEDED
    assert robot.holding(), "closing on the cup must report holding (fingers stopped short, both pads touch)"
    assert 0.3 < robot.gripper_opening() < 0.95
    assert move_to(robot, above(*CUP_XY, lift_z), 2.0, gripper=0.0).status is MotionStatus.SUCCEEDED


@pytest.fixture(params=["xarm6", "panda"])
def cup_robot(request):
    robot = _cup_robot(particles=0, arm=request.param)
    yield robot
    robot.close()


def test_grasp_lifts_the_cup_and_release_leaves_it_upright(cup_robot):
    robot = cup_robot
    _grasp_and_lift(robot)
    assert scoring.lifted_between_fingers(robot, "cup")
    assert scoring.object_pose(robot, "cup").position[2] > 0.12
    assert robot.holding()
    assert not any(scoring.fingers_touching(robot, "cup")), "the weld holds the cup, the fingers do not touch it"
    robot.advance(0.3)
    # the wrist sensor feels the cup's weight (0.15 kg), and only that
    weight = np.mean([robot.wrench() for _ in range(20)], axis=0)
    assert abs(weight[2] + CUP.mass * 9.81) < 0.3 and np.linalg.norm(weight[:2]) < 0.3, weight
    # a motion whose gripper channel carries the measured opening (as "move home" does) keeps the grip
    opening = robot.gripper_opening()
    assert move_to(robot, above(0.42, 0.0, 0.22), 2.0, gripper=opening).status is MotionStatus.SUCCEEDED
    assert robot.holding() and scoring.lifted_between_fingers(robot, "cup")
    target = Pose([0.45, -0.05, 0.0])
    assert move_to(robot, above(0.45, -0.05, GRASP_Z + 0.004), 3.0, gripper=0.0).status is MotionStatus.SUCCEEDED
    robot.set_gripper(1.0)
    run(robot)
    assert not robot.holding()
    assert move_to(robot, above(0.45, -0.05, 0.20), 2.0).status is MotionStatus.SUCCEEDED
    robot.advance(0.5)
    ok, why = scoring.placed(robot, "cup", target)
    assert ok, why
    assert scoring.tilt_deg(scoring.object_pose(robot, "cup")) < 3.0


def test_a_released_object_collides_with_the_fingers_again():
    robot = _cup_robot(particles=0)
    try:
        _grasp_and_lift(robot, lift_z=0.08)
        assert move_to(robot, above(*CUP_XY, GRASP_Z + 0.002), 2.0, gripper=0.0).status is MotionStatus.SUCCEEDED
        robot.set_gripper(1.0)
        run(robot)
        assert robot.grasp.constraint is None and not robot.holding()
        robot.set_gripper(0.0)                           # closing again: the pads must meet the cup's wall
        run(robot)
        assert robot.holding() and robot.gripper_opening() > 0.3
    finally:
        robot.close()


def test_closing_beside_an_object_does_not_move_it(cup_robot):
    robot = cup_robot
    before = scoring.object_pose(robot, "cup")
    move_to(robot, above(CUP_XY[0] - 0.12, CUP_XY[1], GRASP_Z), 2.0)
    robot.set_gripper(0.0)
    run(robot)
    assert not robot.holding() and robot.gripper_opening() < 0.05
    move_to(robot, above(CUP_XY[0] - 0.12, CUP_XY[1], 0.2), 1.0, gripper=0.0)
    distance, angle = scoring.object_pose(robot, "cup").distance_to(before)
    assert distance < 1e-3 and angle < 0.5
    assert robot.grasp.constraint is None


def test_particles_stay_in_a_slowly_carried_cup_and_pour_out_when_tilted():
    robot = _cup_robot(particles=24, box_xy=(0.40, -0.16))
    try:
        assert len(robot.scene.objects["cup"].particles) == 24
        assert scoring.fraction_in_container(robot, "cup") == 1.0
        _grasp_and_lift(robot)
        fractions = []
        robot.add_step_callback(lambda r: fractions.append(scoring.fraction_in_container(r, "cup")))
        over = above(0.40, -0.10, 0.22)
        assert move_to(robot, over, 4.0, gripper=0.0).status is MotionStatus.SUCCEEDED
        assert min(fractions) == 1.0, "no particle may leave the cup during a slow transfer"
        tilted = over.rotated([1, 0, 0], np.radians(110), frame="world")   # the rim swings towards the box
        assert move_to(robot, tilted, 3.0, gripper=0.0).status is MotionStatus.SUCCEEDED
        robot.advance(1.5)
        assert scoring.fraction_in_container(robot, "cup") < 0.3
        assert scoring.fraction_in_box(robot, "box") >= 0.6
        assert scoring.lifted_between_fingers(robot, "cup")
    finally:
        robot.close()


def test_the_gripper_reading_is_the_mean_of_its_joints(empty_robot):
    import pybullet as p

    arm = empty_robot.arm
    empty_robot.set_gripper(0.4)
    for _ in range(12):
        empty_robot.advance(0.02)
        angles = [s[0] for s in p.getJointStates(arm.body, arm.joints.gripper, physicsClientId=arm.client)]
        assert len(set(angles)) > 1                       # the joints differ (independent motors)
        assert arm.gripper_position() == float(np.mean(angles)) == arm.joint_state()[2]
