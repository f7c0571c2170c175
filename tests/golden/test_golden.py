"""Golden outcomes: a dozen campaign episodes must give what ``outcomes.json`` says they give, on any machine.

Verdicts, statuses, reasons by kind and collisions are compared exactly; numbers and trajectories within the
tolerances that ``golden_episodes.py --write`` measured under stand-ins for another machine. A failure here
means the change altered what the robot does in a published campaign. If that is intended, regenerate the
file (``python tests/golden/golden_episodes.py --write``), commit it with the change, and re-run the
campaigns whose numbers docs/ quotes.
"""

from __future__ import annotations

import json

import pytest
from golden_episodes import OUTCOMES, differences, kind_of, label, quantum, run_golden, tolerances_of

from skilldsl.nodes.skill_action import SkillAction
from skilldsl.sim import scoring

DOCUMENT = json.loads(OUTCOMES.read_text())
EPISODES = DOCUMENT["episodes"]


def _golden(campaign: str, **wanted) -> dict:
    for episode in EPISODES:
        fields = {**episode["spec"], **episode["spec"].get("options", {})}
        if episode["campaign"] == campaign and all(fields.get(k) == v for k, v in wanted.items()):
            return episode
    raise LookupError(f"no golden {campaign} episode with {wanted}")


def test_the_golden_set_spans_every_campaign():
    assert {e["campaign"] for e in EPISODES} == {"generalisation", "task", "peg_ring", "wiping"}
    assert len(EPISODES) >= 12


@pytest.mark.parametrize("episode", EPISODES, ids=[label(e["campaign"], e["spec"]) for e in EPISODES])
def test_golden_episode_gives_its_stored_outcome(episode):
    actual = run_golden(episode["campaign"], episode["spec"])
    found = differences(episode["facts"], actual, episode["tolerances"])
    assert not found, (f"{label(episode['campaign'], episode['spec'])} changed (stored at commit "
                       f"{DOCUMENT['commit']}):\n  " + "\n  ".join(found[:20]))


@pytest.mark.parametrize("episode", EPISODES, ids=[label(e["campaign"], e["spec"]) for e in EPISODES])
def test_every_stored_tolerance_is_the_one_its_measured_spread_sets(episode):
    assert episode["tolerances"] == tolerances_of(episode["facts"], episode["spread"])


def test_a_grasp_two_millimetres_off_fails_the_golden_test(monkeypatch):
    episode = _golden("generalisation", skill="pick", encoder="dmp")
    original = SkillAction.start_motion

    def two_millimetres_off(self, env):
        if self.binding.name == "pick" and not getattr(self, "_shifted", False):
            goal, self._shifted = self.goal, True
            self.goal = lambda e: goal(e).translated([0.002, 0.0, 0.0], frame="world")
        return original(self, env)

    monkeypatch.setattr(SkillAction, "start_motion", two_millimetres_off)
    found = differences(episode["facts"], run_golden(episode["campaign"], episode["spec"]), episode["tolerances"])
    assert any("trajectory" in line for line in found), found


def test_a_moved_pour_threshold_fails_the_golden_test(monkeypatch):
    episode = _golden("generalisation", skill="pour", encoder="gmr")
    share = episode["facts"]["runs"][-1]["details"]["fraction_in_box"]
    assert share >= scoring.POUR_SUCCESS_FRACTION
    # above the episode's share, even when it poured everything (a threshold over 1 fails every pour)
    monkeypatch.setattr(scoring, "POUR_SUCCESS_FRACTION", share + 0.05)
    found = differences(episode["facts"], run_golden(episode["campaign"], episode["spec"]), episode["tolerances"])
    assert ".success: False, expected True" in found, found


def test_differences_compares_verdicts_exactly_and_numbers_within_their_tolerance():
    stored = {"success": True, "runs": [{"t": 1.0, "reason": "pour: 92% in the box", "path": [[0.1, 0.2]]}],
              "collisions": 0}
    tolerances = {".runs[0].t": 0.01, ".runs[0].path": 0.001}
    assert differences(stored, stored, tolerances) == []
    assert differences(stored, {**stored, "success": False}, tolerances) == [".success: False, expected True"]
    moved = {**stored, "runs": [{**stored["runs"][0], "t": 1.005, "reason": "pour: 95% in the box"}]}
    assert differences(stored, moved, tolerances) == []              # within its tolerance; the same kind
    moved["runs"][0]["t"] = 1.02
    assert differences(stored, moved, tolerances) == [
        ".runs[0].t: off by 0.02, tolerance 0.01 (expected 1.0, got 1.02)"]
    bent = {**stored, "runs": [{**stored["runs"][0], "path": [[0.1, 0.203]]}]}
    assert differences(stored, bent, tolerances)[0].startswith(".runs[0].path: off by 0.003")
    assert differences(stored, {**stored, "collisions": 1}, tolerances) == [".collisions: 1, expected 0"]
    assert differences(stored, {**stored, "runs": []}, tolerances) == [".runs: 0 items, expected 1"]
    assert differences({"n": 1.0}, {"n": 1.0 + 1e-9}, {}) == [".n: off by 1e-09, tolerance 0 (expected 1.0, "
                                                              "got 1.000000001)"]


def test_reasons_compare_by_kind():
    assert kind_of("reached the goal to 0.5 mm / 0.1 deg in 13.94 s") == "reached the goal to # mm / # deg in # s"
    assert kind_of("collision: link5 hit container at 36.68 s") == "collision: link5 hit container at # s"
    assert kind_of("scene random7000, trial -2") == "scene random7000, trial #"


def test_tolerances_come_from_the_spread_with_a_floor_of_the_stored_digits():
    assert quantum(1.17) == pytest.approx(0.01) and quantum(13.0) == 0.01 and quantum([[0.3309, 0.1]]) == 1e-4
    stored = {"goal_error_mm": 1.17, "end": 13.94, "attempts": 3, "path": [[0.3309, 0.1]]}
    found = tolerances_of(stored, {".goal_error_mm": 0.2, ".attempts": 1})
    assert found == {".goal_error_mm": pytest.approx(0.6), ".end": pytest.approx(0.02), ".attempts": 3.0,
                     ".path": pytest.approx(2e-4)}
