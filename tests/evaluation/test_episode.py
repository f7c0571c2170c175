"""Task AST helpers and one real scored episode on the PyBullet cell (perception, runtime, judge)."""

from __future__ import annotations

from pathlib import Path

import pytest

from skilldsl.api import load_task
from skilldsl.evaluation.episode import direct_skill_calls, run_scored, skill_sequence, with_encoders
from skilldsl.evaluation.judge import skill_kind
from skilldsl.lang.loader import parse_file

ROOT = Path(__file__).resolve().parents[2]
REACH = ROOT / "tasks" / "examples" / "skills" / "reach"
PROBE = """task probe
marker drink = 1
skill reach {{
    path: "{reach}"
    encoder: dmp
}}
tree {{
    sequence memory "probe" {{
        skill reach(goal = pose((0.38, 0.0, 0.42), (180 deg, 0, 90 deg)), duration = 4 s)
        skill reach(goal = pose(pose(drink).position + (0, 0, 0.15), (180 deg, 0, 90 deg)), duration = 4 s)
    }}
}}
"""


def test_skill_kinds_by_name():
    assert [skill_kind(n) for n in ("pick", "PLACE_TO_ALIGN", "pour_into", "reach")] == \
        ["pick", "place", "pour", "other"]


def test_skill_sequence_and_encoder_swap_on_pour_drink():
    task = parse_file(ROOT / "tasks" / "pour_drink.task")   # parsed only: the skill folders may not exist yet
    assert list(direct_skill_calls(task)) == ["pick", "place", "pour"]
    swapped = with_encoders(task, {"place": "dmp"})
    declared = {s.name: s.encoder for s in task.skills}
    assert {s.name: s.encoder for s in swapped.skills} == {**declared, "place": "dmp"}
    partial = skill_sequence(swapped, ["pick", "place"])
    assert [c.skill for c in partial.tree.children] == ["pick", "place"]
    assert partial.tree.children[1] == direct_skill_calls(task)["place"]   # the task's own goal expression
    with pytest.raises(ValueError, match="declares no skill"):
        with_encoders(task, {"wipe": "dmp"})
    robust = parse_file(ROOT / "tasks" / "pour_drink_robust.task")
    with pytest.raises(ValueError, match="directly"):
        skill_sequence(robust, ["pick"])


def test_a_real_episode_is_scored_from_ground_truth_and_repeats_exactly(tmp_path):
    from skilldsl.sim.scene import study_scenarios

    path = tmp_path / "probe.task"
    path.write_text(PROBE.format(reach=REACH))
    scene = study_scenarios()[0].to_dict()
    first = run_scored(load_task(path), scene, seed=0, max_time=30)
    assert first["tree_status"] == "SUCCESS"
    assert [r["status"] for r in first["runs"]] == ["SUCCESS", "SUCCESS"]
    assert all(r["success"] and r["tcp_error_mm"] < 5 for r in first["runs"])
    # the second goal comes from the perceived tag: perception is scored against the true tag pose
    assert first["runs"][1]["goal_error_mm"] < 5
    assert first["perception"]["estimates"] >= 1 and first["perception"]["position_mm_max"] < 5
    assert first["sim_time"] == pytest.approx(sum(r["end"] - r["start"] for r in first["runs"]), abs=0.05)
    assert len(first["runs"][0]["trajectory"][0]) == 3
    second = run_scored(load_task(path), scene, seed=0, max_time=30)
    drop = ("episode_wall_time",)
    assert {k: v for k, v in first.items() if k not in drop} == {k: v for k, v in second.items() if k not in drop}


def test_a_pick_that_never_closes_is_scored_a_failure_although_its_motion_succeeded(tmp_path):
    from skilldsl.sim.scene import study_scenarios

    path = tmp_path / "fake_pick.task"
    text = PROBE.format(reach=REACH).replace("skill reach {", "skill pick {").replace("skill reach(", "skill pick(")
    path.write_text(text)
    result = run_scored(load_task(path), study_scenarios()[0].to_dict(), seed=0, max_time=30)
    assert result["tree_status"] == "SUCCESS"           # the tree is satisfied: both motions arrived
    runs = result["runs"]
    assert [r["kind"] for r in runs] == ["pick", "pick"] and not any(r["success"] for r in runs)
    assert runs[0]["reason"] == "pick: the container is not between the fingers"
    assert result["skill_success"] == {"pick": False}
