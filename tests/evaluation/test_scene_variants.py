"""The ``scenes`` campaign: a task on variants of its own scene (paired across encoders, seeds of the split),
scored by the scorer its scene names; and the ``stacked`` scorer's verdict on a run that stacked nothing."""

from __future__ import annotations

import pytest

from skilldsl.evaluation.campaign import Settings, Target, campaigns, campaigns_for
from skilldsl.evaluation.scene_variants import build, own_scene, summarise

SCENE = """name: cell
objects:
  - {name: cup, kind: cup, xy: [0.36, -0.12], marker_id: 1}
  - {name: block, kind: block, xy: [0.42, 0.12], size: [0.09, 0.09, 0.05], mass: 0, marker_id: 2}
variation:
  cup: {xy: [0.03, 0.03], yaw_deg: 20}
scorer: {kind: stacked, object: cup, onto: block}
"""
TASK = """task idle
marker cup = 1
tree {
    wait(0.2 s)
}
"""


@pytest.fixture
def task(tmp_path):
    (tmp_path / "scenes").mkdir()
    (tmp_path / "scenes" / "idle.yaml").write_text(SCENE)
    (tmp_path / "idle.task").write_text(TASK)
    return tmp_path / "idle.task"


def test_every_encoder_runs_the_same_variants_drawn_from_the_split(task):
    target = Target(str(task))
    specs = build(target, Settings(encoders=("gmr", "dmp"), scenes=4, split="dev"))
    by_encoder = {e: [s for s in specs if s.encoder == e] for e in ("gmr", "dmp")}
    assert [len(v) for v in by_encoder.values()] == [4, 4]
    assert [s.scene for s in by_encoder["gmr"]] == [s.scene for s in by_encoder["dmp"]]       # paired
    assert [s.seed for s in by_encoder["gmr"]] == [700_000, 700_001, 700_002, 700_003]
    cups = {tuple(s.scene["objects"][0]["xy"]) for s in by_encoder["gmr"]}
    assert len(cups) == 4 and all(abs(x - 0.36) <= 0.03 and abs(y + 0.12) <= 0.03 for x, y in cups)
    test = build(target, Settings(encoders=("gmr",), scenes=4, split="test"))
    assert not {s.seed for s in test} & {s.seed for s in specs}                             # never the dev scenes
    assert [s.encoder for s in build(target, Settings(encoders=(), scenes=1))] == ["declared"]


def test_the_campaign_fits_a_task_whose_scene_scores_and_varies_and_only_then(task, tmp_path):
    target = Target(str(task))
    assert [c.name for c in campaigns_for(target)] == ["scenes"]           # exclusive: nothing else runs
    (tmp_path / "scenes" / "idle.yaml").write_text(SCENE.replace("variation:\n  cup: {xy: [0.03, 0.03], yaw_deg: 20}\n",
                                                                 ""))
    with pytest.raises(ValueError, match=r"\(cell\) has no variation: the scenes campaign runs"):
        own_scene(target)
    (tmp_path / "scenes" / "idle.yaml").write_text(SCENE.split("variation:")[0])
    with pytest.raises(ValueError, match=r"\(cell\) has no scorer and no variation"):
        own_scene(target)
    assert "scenes" not in [c.name for c in campaigns_for(target)]
    assert campaigns()["scenes"].exclusive


def test_the_scorer_says_a_run_that_stacked_nothing_failed_though_its_tree_succeeded(task):
    from skilldsl.evaluation.campaign import run_campaign

    campaign = campaigns()["scenes"]
    specs = build(Target(str(task)), Settings(encoders=(), scenes=1, split="dev"))
    (outcome,) = run_campaign(specs, campaign.episode, progress=False)
    assert outcome["status"] == "ok", outcome.get("error")
    assert outcome["tree_status"] == "SUCCESS" and not outcome["success"] and outcome["false_success"]
    assert "the cup is beside the block" in outcome["summary"]
    summary = summarise([outcome])
    assert summary["cells"]["declared"]["success"] == 0 and summary["cells"]["declared"]["false_success"] == 1
    assert "0/1" in campaign.render(summary)
