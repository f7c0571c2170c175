"""The study's PLACE (Table V) end to end: PICK, then PLACE_RELEASE carries the container to the spot beside the
box (goal from the box's tag, seen by the wrist camera) and lets go; scored by the PLACE rule from ground truth
(the container stands, released, upright, within 1.5 cm / 10 deg of where the grasp puts it)."""

from __future__ import annotations

from pathlib import Path

import pytest
from threadpoolctl import threadpool_limits

ROOT = Path(__file__).resolve().parents[2]
TASK = ROOT / "tasks" / "pick_place.task"


@pytest.mark.parametrize("seed", [3, 8])
def test_the_place_goal_is_the_teachers_release_spot(seed):
    from skilldsl.api import compile as compile_task
    from skilldsl.api import load_task
    from skilldsl.nodes import SkillAction
    from skilldsl.nodes.context import RunContext
    from skilldsl.sim import PyBulletRobot, scoring
    from skilldsl.sim.scene import random_scene
    from skilldsl.teaching.scenarios import release_pose

    task = load_task(TASK)
    compiled = compile_task(task)
    [place] = [n for n in compiled.root.iterate() if isinstance(n, SkillAction) and n.binding.name == "place_release"]
    with PyBulletRobot(random_scene(seed, particles=0), seed=0) as robot:
        context = RunContext(scoring.TruthRobot(robot), params=dict(compiled.params), marker_ids=dict(task.marker_ids))
        distance, angle = place.goal(context.environment()).distance_to(release_pose(scoring.object_pose(robot,
                                                                                                         "drop_box")))
    assert distance < 1e-3 and angle < 0.5


def test_pick_then_place_release_lets_go_of_the_container_at_the_spot():
    from skilldsl.api import load_task
    from skilldsl.evaluation.episode import run_scored
    from skilldsl.sim.scene import random_scene

    with threadpool_limits(1):
        result = run_scored(load_task(TASK), random_scene(3).to_dict(), seed=3)
    assert result["tree_status"] == "SUCCESS", result["tree_reason"]
    assert result["skill_success"] == {"pick": True, "place": True}, result["first_failure"]
    place = next(r for r in result["runs"] if r["skill"] == "place_release")
    assert place["reason"].startswith("place: placed"), place["reason"]     # released, standing, on target
    assert result["collisions"] == 0
