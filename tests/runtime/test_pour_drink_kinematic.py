"""POUR_DRINK (plain and robust) as a dry run on the kinematic robot: the tree, the goal expressions and the
skills' models work together before any physics. Skipped until the taught skills (skills/pick, place, pour
with demonstrations) are in the repository."""

from pathlib import Path

import pytest

import skilldsl
from skilldsl.robot.kinematic import KinematicRobot

ROOT = Path(__file__).resolve().parents[2]
SKILLS = [ROOT / "skills" / name / "demos" for name in ("pick", "place", "pour")]
# the container's tag (drink = 1) on a tab at its rim, graspable on the container's axis (the task's
# grasp_offset, in the tag's axes), and the drop box's tag (box = 2)
SCENE = {"markers": {1: {"position": [0.45, -0.15, 0.09], "rpy_deg": [0, 0, 0], "graspable": True,
                         "grasp_point": [0.0, 0.053, -0.0355]},
                     2: {"position": [0.45, 0.15, 0.05], "rpy_deg": [0, 0, 0]}}}

pytestmark = pytest.mark.skipif(not all(folder.is_dir() and any(folder.glob("*.csv")) for folder in SKILLS),
                                reason="taught skills (skills/pick, place, pour) not generated yet")


@pytest.mark.parametrize("name", ["pour_drink.task", "pour_drink.yaml"])
def test_pour_drink_dry_run_succeeds(name):
    robot = KinematicRobot(SCENE)
    result = skilldsl.run_task(ROOT / "tasks" / name, robot=robot, max_time=200)
    assert result.status == "SUCCESS", (result.reason, [(o.node, o.status, o.message) for o in result.outcomes])
    assert [o.node.rsplit("/", 1)[-1] for o in result.skills()][-1] == "pour"
    assert robot.holding()  # POUR_DRINK ends with the container still in the hand


@pytest.mark.parametrize("name", ["pour_drink_robust.task", "pour_drink_robust.yaml"])
def test_the_robust_dry_run_pours_then_cannot_see_the_result(name):
    """The robust task checks the pour by the particles the wrist camera sees in the box: a robot without a
    camera runs every skill (the held container's tilt is the kinematic robot's own answer) and fails there."""
    robot = KinematicRobot(SCENE)
    result = skilldsl.run_task(ROOT / "tasks" / name, robot=robot, max_time=200)
    assert [o.node.rsplit("/", 1)[-1] for o in result.skills()] == ["pick", "place", "pour"]  # aligned: no second PLACE
    assert result.status == "FAILURE" and "particles_in" in result.reason
    assert result.reason.endswith("the robot has no wrist camera")


def test_pour_drink_without_the_drop_box_fails_with_not_visible():
    robot = KinematicRobot(SCENE)
    robot.set_marker_visible(2, False)
    result = skilldsl.run_task(ROOT / "tasks" / "pour_drink.task", robot=robot, max_time=200)
    assert result.status == "FAILURE" and "marker 'box' not visible" in result.reason, result.reason
