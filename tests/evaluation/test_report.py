"""Summaries and markdown tables of the generalisation (Table V) and task (Table VI) campaigns."""

from __future__ import annotations

import json

from skilldsl.evaluation import generalisation, tasks
from skilldsl.evaluation.report import fraction, table, write_json


def _gen(skill, encoder, valid=True, success=True, reason="", status="ok"):
    outcome = {"status": status, "error": None if status == "ok" else "RuntimeError: boom",
               "spec": {"encoder": encoder, "options": {"skill": skill}}, "wall_time": 2.0}
    if status == "ok":
        outcome.update(valid=valid, success=success, reason=reason, sim_time=10.0,
                       perception={"position_mm_mean": 1.0, "angle_deg_mean": 0.5})
    return outcome


def _task(encoder, variant, scene_set, name, ssr, collisions=0, tree="FAILURE", status="ok"):
    outcome = {"status": status, "error": None if status == "ok" else "RuntimeError: boom",
               "spec": {"encoder": encoder, "options": {"variant": variant, "scene_set": scene_set,
                                                         "scene_name": name}}, "wall_time": 3.0}
    if status == "ok":
        success = all(ssr) and collisions == 0
        outcome.update(success=success, ssr=dict(zip(("pick", "place", "pour"), ssr, strict=True)),
                       reason="" if success else "pour: 10% of the particles in the box", collisions=collisions,
                       tree_status=tree, false_success=tree == "SUCCESS" and not success, sim_time=40.0,
                       episode_wall_time=4.0, perception={"position_mm_mean": 1.0, "position_mm_max": 2.0,
                                                          "angle_deg_mean": 0.3, "angle_deg_max": 0.9})
    return outcome


def test_fraction_and_table_layout():
    assert fraction(2, 3) == "2/3 (67%, 20-94%)"       # with its 95% Wilson interval
    assert fraction(0, 0) == "-"
    assert table(["a", "b"], [["x", 1]]).splitlines() == ["| a | b |", "|:---|---:|", "| x | 1 |"]


def test_generalisation_summary_counts_only_valid_trials():
    outcomes = [_gen("pick", "gmr"), _gen("pick", "gmr"), _gen("pick", "gmr", success=False, reason="missed"),
                _gen("pick", "dmp", status="error"), _gen("place", "gmr", valid=False, success=False,
                                                          reason="setup: pick failed"),
                _gen("place", "gmr")]
    summary = generalisation.summarise(outcomes)
    pick = summary["cells"]["pick"]
    assert (pick["gmr"]["success"], pick["gmr"]["valid"], pick["gmr"]["rate"]) == (2, 3, 0.6667)
    assert pick["gmr"]["reasons"] == {"missed": 1}
    assert pick["dmp"]["errors"] == 1 and pick["dmp"]["rate"] is None
    assert summary["cells"]["place"]["gmr"]["invalid"] == 1
    markdown = generalisation.render(summary)
    assert "| PICK | 2/3 (67%, 20-94%) | 0/0" not in markdown   # no trials is '-', not 0/0
    assert "| PICK | 2/3 (67%, 20-94%) | - |" in markdown
    assert "| PLACE | 1/1 (100%, 20-100%) | - |" in markdown
    assert "place/gmr: 1 invalid, 0 errors" in markdown
    # the study's Table V beside ours
    assert "| PICK | 9/15 (60%, 35-81%) | 15/15 (100%, 79-100%) | 14/15 (93%, 70-99%) |" in markdown
    json.dumps(summary)


def test_task_summary_tsr_ssr_and_false_successes():
    outcomes = [
        _task("gmr", "pour_drink", "study", "scenario1", (True, True, True)),
        _task("gmr", "pour_drink", "study", "scenario2", (True, False, False)),
        _task("gmr", "pour_drink", "study", "scenario3", (True, True, False), tree="SUCCESS"),
        _task("gmr", "pour_drink", "study", "scenario4", (True, True, True), collisions=1),
        _task("gmr", "pour_drink_robust", "study", "scenario1", (True, True, True)),
        _task("gmr", "pour_drink_robust", "random", "random0", (False, False, False)),
        _task("gmr", "pour_drink_robust", "random", "random1", (True, True, True), status="error"),
    ]
    summary = tasks.summarise(outcomes)
    plain = summary["cells"]["study"]["pour_drink"]["gmr"]
    assert plain["tsr"] == 1 and plain["ssr"] == {"pick": 4, "place": 3, "pour": 2}
    assert plain["false_success"] == 1 and plain["total"] == 4
    rnd = summary["cells"]["random"]["pour_drink_robust"]["gmr"]
    assert (rnd["total"], rnd["errors"], rnd["tsr"]) == (2, 1, 0)
    assert summary["study_scenarios"]["scenario2"]["pour_drink/gmr"] == 2     # PLACE failed
    assert summary["study_scenarios"]["scenario4"]["pour_drink/gmr"] == 4     # collision
    assert summary["study_scenarios"]["scenario1"]["pour_drink_robust/gmr"] == 5
    markdown = tasks.render(summary)
    assert "| TSR | 1/4 (25%, 4-70%) | 1/1 (100%, 20-100%) |" in markdown
    assert "| SSR_PLACE | 3/4 (75%, 30-96%) | 1/1 (100%, 20-100%) |" in markdown
    assert "| Metric | gmr pour_drink | gmr pour_drink_robust |" in markdown
    assert "| TSR | 1/4 (25%, 4-70%) | 0/4 (0%, 0-49%) | 3/4 (75%, 30-96%) |" in markdown      # the study's Table VI


def test_json_dump_round_trips(tmp_path):
    data = {"a": [1, 2.5, None], "b": {"c": "d"}}
    path = write_json(tmp_path / "sub" / "x.json", data)
    assert json.loads(path.read_text()) == data


def test_plots_write_pngs(tmp_path):
    from skilldsl.evaluation import plots

    run = {"kind": "pick", "success": True, "trajectory": [[0.3, 0.0, 0.2], [0.35, 0.05, 0.1]]}
    outcomes = [{"status": "ok", "spec": {"encoder": e, "options": {"scene_set": "study"}}, "runs": [run]}
                for e in ("gmr", "dmp")]
    figure = plots.trajectories_figure(outcomes, tmp_path / "t.png", "paths")
    assert figure.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    summary = tasks.summarise([_task("gmr", "pour_drink", "study", "scenario1", (True, False, False)),
                               _task("gmr", "pour_drink", "random", "random0", (True, True, True))])
    assert plots.scenario_figure(summary, tmp_path / "s.png").stat().st_size > 1000
    assert plots.trajectories_figure([], tmp_path / "none.png", "x") is None


def test_failure_reasons_of_one_kind_count_together():
    from skilldsl.evaluation.report import _reasons, reason_kind

    assert reason_kind("place failure: refused: unreachable pose at t=7.36 s (TCP [0.577, 0.317, 0.284] m): "
                       "within the joint limits the arm gets no closer than 2.9 mm") == \
        "place failure: refused: unreachable pose"
    assert reason_kind("pour: 71% of the particles in the box") == "pour: #% of the particles in the box"
    assert reason_kind("collision during pick: xarm_gripper_base_link hit container at 6.42 s") == \
        "collision during pick: xarm_gripper_base_link hit container"
    assert reason_kind("collision during pour: link6 hit drop_box at 3.1 s") == \
        "collision during pour: link6 hit drop_box"
    assert reason_kind("goal not visible: marker 'box' not visible") == "goal not visible: marker 'box' not visible"
    reasons = {"pour: 71% of the particles in the box": 1, "pour: 42% of the particles in the box": 2,
               "goal not visible: marker 'box' not visible": 1}
    assert _reasons(reasons) == "3x pour: #% of the particles in the box; 1x goal not visible: marker 'box' not visible"


def test_study_ssr_counts_no_skill_after_an_earlier_failure():
    from skilldsl.evaluation.tasks import study_ssr

    assert study_ssr({"pick": True, "place": True, "pour": True}) == {"pick": True, "place": True, "pour": True}
    assert study_ssr({"pick": True, "place": False, "pour": True}) == {"pick": True, "place": False, "pour": False}
    assert study_ssr({"pick": False, "place": True, "pour": True}) == {"pick": False, "place": False, "pour": False}
    assert study_ssr({"pick": True}) == {"pick": True, "place": False, "pour": False}


def test_a_recovered_episode_that_collided_is_said_to_fail_on_its_collision():
    from skilldsl.evaluation.tasks import _failure_reason

    result = {"first_failure": "pick: the container is not between the fingers", "tree_reason": "",
              "first_collision": "collision: xarm_gripper_base_link hit container at 15.12 s"}
    recovered = {"pick": True, "place": True, "pour": True}
    assert _failure_reason(recovered, result) == result["first_collision"]
    assert _failure_reason({"pick": False, "place": False, "pour": False}, result) == result["first_failure"]
