"""A skill fails when its motion ends farther from its goal than its tolerance (skill.yaml, per call), and when
the wrist feels an unexpected contact above its limit; the contact percept (``contact(f)``) sees the held
load as no contact, arms only once the tool hangs still and free, and keeps its peak until a motion arrives."""

from __future__ import annotations

import numpy as np
import pytest
from analytic_demos import make_demos, write_skill

import skilldsl
from skilldsl.demos import DEFAULT_DT, Trajectory
from skilldsl.encoders import Encoder, Rollout, register_encoder
from skilldsl.perception.contact import ContactMonitor
from skilldsl.robot.kinematic import KinematicRobot


@register_encoder
class ShortOfTheGoal(Encoder):
    """A straight line that stops ``reach`` of the way to the goal (a motion that ends where it ends)."""

    name = "test_short"
    _learned = ()

    def __init__(self, reach: float = 0.9, dt: float = DEFAULT_DT, smoothing_s: float = 0.0):
        super().__init__(dt=dt, smoothing_s=smoothing_s)
        self.reach = reach

    def _fit(self, states, demos):
        pass

    def _generate(self, start, goal, duration, dt, **params):
        t = np.arange(0.0, (duration or self.mean_duration_) + 1e-9, dt)
        phase = t / t[-1]
        return Rollout(t, start + np.outer(phase * self.reach, goal - start), phase)


SCENE = {"home": {"position": [0.3, 0.0, 0.3], "rpy_deg": [180, 0, 0]}}
TASK = """task reach
skill reach {{
    path: "{folder}"
    encoder: test_short
}}
tree {{
    skill reach(goal = pose((0.3, 0.3, 0.3), (180 deg, 0 deg, 0 deg)){params})
}}
"""


#: put down until it touches: the guard stops the motion at the first contact, which the condition then reads
GUARDED = """task put_down
skill reach {{
    path: "{folder}"
    encoder: test_short
}}
tree {{
    fallback memory {{
        guard(not contact(3 N)) {{
            skill reach(goal = pose((0.3, 0.3, 0.3), (180 deg, 0 deg, 0 deg)), tolerance = false, contact = false)
        }}
        condition contact(3 N)
    }}
}}
"""


def _run(tmp_path, params: str = "", yaml_extra: str = ""):
    folder = write_skill(tmp_path / "reach", make_demos(3),
                         f"name: reach\nencoder: test_short\ngripper_scale: unit\n{yaml_extra}")
    path = tmp_path / "reach.task"
    path.write_text(TASK.format(folder=folder, params=params))
    return skilldsl.run_task(path, robot=KinematicRobot(SCENE), max_time=30)


def test_a_motion_ending_beyond_the_default_tolerance_fails_saying_how_far(tmp_path):
    result = _run(tmp_path)     # 30 cm to go, 90% of it done: 30 mm short
    (outcome,) = result.skills()
    assert outcome.status == "FAILURE"
    assert outcome.message == "ended 30.0 mm / 0.0 deg from the goal, tolerance 10 mm / 5 deg"


@pytest.mark.parametrize("params, yaml_extra", [(", tolerance = (4 cm, 3 deg)", ""),
                                                (", tolerance = false", ""),
                                                ("", "tolerance: {position: 0.05, angle_deg: 3}\n"),
                                                ("", "tolerance: off\n")])
def test_the_tolerance_of_a_call_or_of_skill_yaml_decides(tmp_path, params, yaml_extra):
    (outcome,) = _run(tmp_path, params, yaml_extra).skills()
    assert outcome.status == "SUCCESS" and outcome.message.startswith("reached the goal to 30.0 mm")


def test_a_tighter_tolerance_per_call_fails_where_skill_yaml_would_pass(tmp_path):
    result = _run(tmp_path, ", tolerance = (2 cm, 3 deg)", "tolerance: {position: 0.05, angle_deg: 3}\n")
    assert result.skills()[0].message == "ended 30.0 mm / 0.0 deg from the goal, tolerance 20 mm / 3 deg"


def test_a_bad_tolerance_in_skill_yaml_is_located(tmp_path):
    from skilldsl.errors import SkillError
    from skilldsl.skills.settings import SkillSettings

    folder = write_skill(tmp_path / "reach", make_demos(3),
                         "name: reach\nencoder: test_short\ntolerance: {position: 5, angle: 3}\n")
    with pytest.raises(SkillError) as raised:
        SkillSettings.load(folder)
    assert (raised.value.line, raised.value.column) == (3, 12) and "position: METRES, angle_deg" in str(raised.value)


class ScriptedWrench(KinematicRobot):
    """A kinematic robot whose wrist reads ``forces`` [N] one per control step, counting its readings."""

    def __init__(self, forces):
        super().__init__(SCENE)
        self.forces, self.readings = [np.asarray(f, dtype=float) for f in forces], 0

    def wrench(self) -> np.ndarray:
        self.readings += 1
        step = min(int(round(self.time / self.control_period)), len(self.forces) - 1)
        return np.concatenate([self.forces[step], np.zeros(3)])


def _hold_still(robot) -> Trajectory:
    pose = robot.tcp_pose()
    return Trajectory(np.array([0.0, 10.0]), np.vstack([pose.position] * 2), np.vstack([pose.quaternion] * 2),
                      np.zeros(2))


def _readings(robot, monitor, steps: int) -> list[float]:
    values = []
    for _ in range(steps):
        values.append(monitor.read())
        robot.advance(robot.control_period)
    return values


def test_a_held_load_and_a_lift_off_are_not_contacts_a_touch_is_and_its_peak_stays():
    weight = (0.0, 0.0, -2.2)
    lift_off = [(1.0, 0.7, 16.3)] * 3 + [(-2.3, 11.5, 14.9), (0.3, 0.6, 0.9), (0.1, -0.2, -1.4)]
    touch = [(0.0, 0.0, 4.8)] * 2
    robot = ScriptedWrench(lift_off + [weight] * 8 + touch + [weight] * 4)
    monitor = ContactMonitor(robot)
    monitor.start(_hold_still(robot))
    values = _readings(robot, monitor, len(robot.forces))
    # nothing until five steady free readings (the cup's weight); then the table pushing 4.8 N up: 7 N
    assert max(values[:14]) == 0.0
    assert values[14] == pytest.approx(7.0) and monitor.peak == pytest.approx(7.0)
    assert values[-1] == pytest.approx(0.0) and monitor.peak == pytest.approx(7.0)   # the peak stays
    monitor.arrived()
    assert monitor.peak == 0.0


def test_the_percept_reads_once_per_step_and_not_while_the_fingers_move():
    robot = ScriptedWrench([(0.0, 0.0, 0.0)] * 6 + [(9.0, 0.0, 0.0)] * 4)
    monitor = ContactMonitor(robot)
    still = _hold_still(robot)
    closing = Trajectory(np.array([0.0, 0.04, 10.0]), np.vstack([still.position[0]] * 3),   # a grasp
                         np.vstack([still.quaternion[0]] * 3), np.array([1.0, 0.0, 0.0]))
    monitor.start(closing)
    assert max(_readings(robot, monitor, 10)) == 0.0 and robot.readings <= 1
    monitor.start(_hold_still(robot))
    monitor.read()
    monitor.read()
    assert robot.readings <= 2                  # asked twice at one robot time: one reading
    untouched = ScriptedWrench([(0.0, 0.0, 0.0)])
    ContactMonitor(untouched).start(_hold_still(untouched))
    assert untouched.readings == 0              # never asked, never read (no sensor noise drawn)


def test_an_unexpected_contact_stops_the_skill_and_a_guard_on_contact_stops_a_motion(tmp_path):
    folder = write_skill(tmp_path / "reach", make_demos(3), "name: reach\nencoder: test_short\ncontact: 4\n")
    text = TASK.format(folder=folder, params=", tolerance = false")
    path = tmp_path / "reach.task"
    path.write_text(text)
    bump = [(0.0, 0.0, -1.0)] * 50 + [(5.0, 0.0, -1.0)] * 400
    result = skilldsl.run_task(path, robot=ScriptedWrench(bump), max_time=30)
    (outcome,) = result.skills()
    assert outcome.status == "FAILURE" and outcome.message.startswith("unexpected contact: 5.0 N at the wrist 1.0 s in")
    path.write_text(GUARDED.format(folder=folder))
    result = skilldsl.run_task(path, robot=ScriptedWrench(bump), max_time=30)
    assert result.status == "SUCCESS", result.reason
    assert result.skills()[0].status == "HALTED" and 0.9 < result.skills()[0].end < 1.2
