"""The wiping report: goals computed from episode outcomes (synthetic outcomes, no simulation)."""

import math

import pytest

from skilldsl.wiping.experiments import build_specs, render, spec_from_options, summarise


def _outcome(name, success=True, rms=0.8, status="ok"):
    spec = {"options": {"name": name, "parts": 10, "force": 10.0}}
    if status != "ok":
        return {"status": status, "error": "boom", "spec": spec}
    return {"status": "ok", "spec": spec, "name": name, "success": success, "task_status": "SUCCESS",
            "reason": "", "duration": 30.0, "parts": 10, "parts_in_zone": 10 if success else 7, "setpoint": 10.0,
            "force_rms_error": rms, "force_max_error": 3 * rms, "force_samples": 700, "recoveries": 1,
            "off_track": 1, "disturbances": [[5.0, 6.5]], "pushed_during": ["wipe"], "skill_runs": {}}


def _campaign(failures=0, rms=0.8, error=False):
    out = [_outcome(f"experiment {k}") for k in (1, 2, 3)]
    out += [_outcome(f"random {k}", success=k >= failures, rms=rms) for k in range(20)]
    if error:
        out[3] = _outcome("random 0", status="error")
    return out


def test_all_goals_met():
    summary = summarise(_campaign())
    assert all(summary["goals"].values())
    c = summary["campaign"]
    assert (c["episodes"], c["success_rate"], c["parts_in_zone"], c["parts"]) == (20, 1.0, 200, 200)
    assert c["disturbances_during_wiping"] == 20 and c["recoveries"] == 20
    assert "| experiment 1 | yes | 10/10 | 0.80 (8.0%) |" in render(summary)


@pytest.mark.parametrize(("failures", "met"), [(1, True), (2, False)])   # 19/20 = 95% meets the goal
def test_success_rate_goal(failures, met):
    summary = summarise(_campaign(failures=failures))
    assert summary["goals"]["campaign_success_rate_at_least_95%"] is met
    assert summary["campaign"]["parts_in_zone"] == 200 - 3 * failures


def test_force_goal_is_20_percent_of_the_setpoint():
    assert summarise(_campaign(rms=1.99))["goals"]["force_rms_within_20%"]
    assert not summarise(_campaign(rms=2.01))["goals"]["force_rms_within_20%"]


def test_an_episode_that_raised_counts_as_a_failure():
    summary = summarise(_campaign(error=True))
    row = summary["campaign"]["episodes_detail"][0]
    assert row["success"] is False and row["reason"] == "boom" and math.isnan(row["force_rms_error"])
    assert summary["campaign"]["success_rate"] == pytest.approx(19 / 20)


def test_specs_round_trip_through_json_options():
    specs = build_specs("tasks/wipe_table.task", episodes=4, seed=3)
    assert [s.options["keep_path"] for s in specs] == [True] * 3 + [False] * 4
    spec, keep = spec_from_options(specs[1].options)
    assert spec.name == "experiment 2" and len(spec.disturbances) == 2 and keep
    again = build_specs("tasks/wipe_table.task", episodes=4, seed=3)
    assert [s.options for s in again] == [s.options for s in specs]      # deterministic per seed
