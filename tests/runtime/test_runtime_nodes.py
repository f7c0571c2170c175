"""Leaves on the kinematic robot: conditions answer at once from perception, gripper sensing, wrench and
the blackboard; a skill action fails cleanly when its goal is not seen or its motion is refused, uses a
remembered marker, and stops the robot when halted."""

import numpy as np
import py_trees
import pytest
from analytic_demos import make_demos, write_skill

from skilldsl import nodes
from skilldsl.geometry import Pose
from skilldsl.robot import MotionStatus
from skilldsl.robot.kinematic import KinematicRobot
from skilldsl.runtime.loop import run

S, F = py_trees.common.Status.SUCCESS, py_trees.common.Status.FAILURE
DOWN = [180, 0, 0]
SCENE = {"home": {"position": [0.3, -0.1, 0.2], "rpy_deg": DOWN},
         "markers": {3: {"position": [0.45, 0.10, 0.05], "rpy_deg": [0, 0, 0], "graspable": True},
                     7: {"position": [0.30, -0.10, 0.0], "visible": False}}}


def tick_once(leaf, robot, **context):
    context = nodes.RunContext(robot, marker_ids={"cup": 3, "box": 7}, **context)
    tree = py_trees.trees.BehaviourTree(leaf)
    tree.setup(context=context)
    tree.tick()
    return leaf.status, leaf.feedback_message


def test_marker_visible_reads_perception_now():
    robot = KinematicRobot(SCENE)
    assert tick_once(nodes.MarkerVisible("cup?", nodes.constant("cup")), robot)[0] is S
    status, message = tick_once(nodes.MarkerVisible("box?", nodes.constant("box")), robot)
    assert status is F and message == "marker 'box' not visible"
    robot.set_marker_visible(7, True)
    assert tick_once(nodes.MarkerVisible("box?", nodes.constant("box")), robot)[0] is S
    assert tick_once(nodes.MarkerVisible("by id", nodes.constant(7)), robot)[0] is S


def test_holding_and_near_and_force():
    robot = KinematicRobot(SCENE)
    assert tick_once(nodes.Holding("holding"), robot)[0] is F
    home = robot.home_pose
    close_by = nodes.constant(home.translated([0.004, 0, 0], "world").rotated([0, 0, 1], np.radians(3)))
    assert tick_once(nodes.Near("near", close_by, position_tol=0.005), robot)[0] is S
    assert tick_once(nodes.Near("near", close_by, position_tol=0.003), robot)[0] is F
    assert tick_once(nodes.Near("near", close_by, position_tol=0.005, angle_tol_deg=2.0), robot)[0] is F
    assert tick_once(nodes.Near("near", close_by, position_tol=0.005, angle_tol_deg=4.0), robot)[0] is S
    robot.set_wrench([3.0, 0.0, -4.0, 0.0, 0.0, 0.5])
    assert tick_once(nodes.ForceAbove("f", 4.9), robot)[0] is S  # |f| = 5 N
    assert tick_once(nodes.ForceAbove("f", 5.1), robot)[0] is F
    assert tick_once(nodes.ForceAbove("fz", 3.5, axis="z"), robot)[0] is S
    assert tick_once(nodes.ForceAbove("tz", 0.4, torque=True), robot)[0] is S


def test_blackboard_comparisons():
    robot = KinematicRobot()
    py_trees.blackboard.Blackboard.storage.clear()
    status, message = tick_once(nodes.BlackboardCompare("bb", "count", "==", nodes.constant(3)), robot)
    assert status is F and message == "blackboard variable 'count' is not set"
    py_trees.blackboard.Blackboard.set("/count", 0.1 + 0.2)
    assert tick_once(nodes.BlackboardCompare("bb", "count", "==", nodes.constant(0.3)), robot)[0] is S
    assert tick_once(nodes.BlackboardCompare("bb", "count", "<", nodes.constant(0.3)), robot)[0] is F
    assert tick_once(nodes.BlackboardCompare("bb", "count", ">=", nodes.constant(0.3)), robot)[0] is S
    assert tick_once(nodes.BlackboardCompare("bb", "count"), robot)[0] is S  # set and truthy
    py_trees.blackboard.Blackboard.set("/count", "three")
    assert tick_once(nodes.BlackboardCompare("bb", "count", "<", nodes.constant(3)), robot)[0] is F


def test_set_blackboard_then_expression_condition():
    robot = KinematicRobot()
    py_trees.blackboard.Blackboard.storage.clear()
    assert tick_once(nodes.SetBlackboard("set", "n", nodes.constant(4)), robot)[0] is S
    condition = nodes.ExpressionCondition("n even", lambda env: env.blackboard("n") % 2 == 0)
    assert tick_once(condition, robot)[0] is S


@pytest.fixture(scope="module")
def reach(tmp_path_factory):
    folder = write_skill(tmp_path_factory.mktemp("skills") / "reach", make_demos(3),
                         "name: reach\nencoder: dmp\nencoders:\n  dmp: {n_basis: 10}\n")
    return nodes.SkillBinding("reach", folder, "dmp")


def cup_goal(env):
    return env.marker_pose("cup").rotated([1, 0, 0], np.pi)


def skill_run(binding, robot, goal=cup_goal, max_time=20.0, **kwargs):
    action = nodes.SkillAction("reach", binding, goal=goal, **kwargs)
    context = nodes.RunContext(robot, marker_ids={"cup": 3, "box": 7})
    return action, run(action, context, max_time=max_time)


def test_skill_reaches_a_goal_from_perception(reach):
    robot = KinematicRobot(SCENE)
    action, result = skill_run(reach, robot)
    assert result.status == "SUCCESS" and "reached the goal" in result.outcomes[0].message
    goal = Pose([0.45, 0.10, 0.05], [1, 0, 0, 0])
    distance, angle = robot.tcp_pose().distance_to(goal)
    assert distance < 2e-3 and angle < 1.0
    assert action.trajectory.start.distance_to(SCENE_HOME)[0] < 1e-9  # generated from where the TCP was


SCENE_HOME = Pose([0.3, -0.1, 0.2], [1, 0, 0, 0])


def test_skill_fails_when_its_goal_marker_is_not_visible(reach):
    robot = KinematicRobot(SCENE)
    _, result = skill_run(reach, robot, goal=lambda env: env.marker_pose("box"))
    assert result.status == "FAILURE" and result.outcomes[0].message == "marker 'box' not visible"
    assert robot.tcp_pose() == robot.home_pose and robot.motion().status is MotionStatus.IDLE


def test_skill_uses_a_marker_remembered_from_an_earlier_look(reach):
    robot = KinematicRobot(SCENE)
    context = nodes.RunContext(robot, marker_ids={"cup": 3})
    context.look()
    robot.set_marker_visible(3, False)
    result = run(nodes.SkillAction("reach", reach, goal=cup_goal), context)
    assert result.status == "SUCCESS"


def test_a_refused_motion_fails_the_skill_and_moves_nothing(reach):
    robot = KinematicRobot(dict(SCENE, workspace={"min": [0.0, -0.5, 0.08], "max": [1.0, 0.5, 1.0]}))
    _, result = skill_run(reach, robot)
    assert result.status == "FAILURE"
    assert result.outcomes[0].message.startswith("motion refused: trajectory leaves the workspace")
    assert robot.tcp_pose() == robot.home_pose


def test_a_start_away_from_the_tcp_is_refused(reach):
    robot = KinematicRobot(SCENE)
    far = nodes.constant(SCENE_HOME.translated([0.1, 0, 0], "world"))
    _, result = skill_run(reach, robot, start=far)
    assert result.status == "FAILURE" and "from the TCP" in result.outcomes[0].message


def test_halting_a_running_skill_stops_the_robot(reach):
    robot = KinematicRobot(SCENE)
    action = nodes.SkillAction("reach", reach, goal=cup_goal)
    timeout = nodes.RobotClockTimeout("timeout", action, duration=1.0)
    result = run(timeout, nodes.RunContext(robot, marker_ids={"cup": 3}))
    assert result.status == "FAILURE" and result.outcomes[0].status == "HALTED"
    assert robot.motion().status is MotionStatus.IDLE
    frozen = robot.tcp_pose()
    assert frozen.distance_to(robot.home_pose)[0] > 0.01  # it was moving
    robot.advance(2.0)
    assert robot.tcp_pose() == frozen


def test_skill_per_call_parameters(reach):
    robot = KinematicRobot(SCENE)
    slow, _ = skill_run(reach, robot, params={"temporal_scale": nodes.constant(2.0)})
    robot = KinematicRobot(SCENE)
    fast, _ = skill_run(reach, robot)
    assert slow.trajectory.duration > 1.5 * fast.trajectory.duration
    robot = KinematicRobot(SCENE)
    _, result = skill_run(reach, robot, params={"shape_scale": nodes.constant(2.0)})
    assert result.status == "FAILURE" and "does not take shape_scale" in result.outcomes[0].message


def test_preempting_a_running_skill_stops_the_robot(reach):
    robot = KinematicRobot(SCENE)
    done = nodes.ExpressionCondition("t > 0.51 s", lambda env: env.robot.time > 0.51)
    action = nodes.SkillAction("reach", reach, goal=cup_goal)
    selector = py_trees.composites.Selector("until", memory=False, children=[done, action])
    result = run(selector, nodes.RunContext(robot, marker_ids={"cup": 3}))
    assert result.status == "SUCCESS" and result.duration == pytest.approx(0.52)
    halted = result.outcomes[-1]
    assert halted.status == "HALTED" and halted.message == "'until' ended with SUCCESS ('t > 0.51 s' SUCCESS)"
    assert robot.motion().status is MotionStatus.IDLE
    frozen = robot.tcp_pose()
    robot.advance(1.0)
    assert robot.tcp_pose() == frozen


def test_set_blackboard_keeps_one_client_however_often_it_is_set_up():
    leaf = nodes.SetBlackboard("set k", "k", nodes.constant(1))
    tree = py_trees.trees.BehaviourTree(leaf)
    before = len(py_trees.blackboard.Blackboard.clients)
    for _ in range(3):  # a tree run three times (a campaign's episodes) is set up three times
        run(tree, KinematicRobot(), max_time=0.1)
    assert len(py_trees.blackboard.Blackboard.clients) - before <= 1
    assert py_trees.blackboard.Blackboard.storage["/k"] == 1


@pytest.mark.parametrize("current", [2, 5, 7.5, True, np.float64(4.0), "three", (1, 2), None])
@pytest.mark.parametrize("op", ["<", "<=", ">", ">=", "==", "!="])
def test_a_comparison_with_a_constant_answers_as_the_general_path(op, current):
    """The storage fast path of ``bb.x < 5`` (a constant number) gives the general path's status and message."""
    robot = KinematicRobot()
    py_trees.blackboard.Blackboard.storage.clear()
    if current is not None:
        py_trees.blackboard.Blackboard.set("/x", current)
    fast = tick_once(nodes.BlackboardCompare("bb", "x", op, nodes.constant(5)), robot)
    general = tick_once(nodes.BlackboardCompare("bb", "x", op, lambda env: 5), robot)
    assert fast == general
