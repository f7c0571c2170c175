"""Golden outcomes: a dozen campaign episodes must give what ``outcomes.json`` says they give.

A failure here means the change altered what the robot does in a published campaign. If that is intended,
regenerate the file (``python tests/golden/golden_episodes.py --write``), commit it with the change, and
re-run the campaigns whose numbers docs/ quotes.
"""

from __future__ import annotations

import json

import pytest
from golden_episodes import OUTCOMES, differences, label, run_golden

DOCUMENT = json.loads(OUTCOMES.read_text())
EPISODES = DOCUMENT["episodes"]


def test_the_golden_set_spans_every_campaign():
    assert {e["campaign"] for e in EPISODES} == {"generalisation", "task", "peg_ring", "wiping"}
    assert len(EPISODES) >= 12


@pytest.mark.parametrize("episode", EPISODES, ids=[label(e["campaign"], e["spec"]) for e in EPISODES])
def test_golden_episode_gives_its_stored_outcome(episode):
    actual = run_golden(episode["campaign"], episode["spec"])
    found = differences(episode["facts"], actual)
    assert not found, (f"{label(episode['campaign'], episode['spec'])} changed (stored at commit "
                       f"{DOCUMENT['commit']}):\n  " + "\n  ".join(found[:20]))


def test_differences_finds_what_changed():
    stored = {"success": True, "runs": [{"t": 1.0, "reason": ""}], "n": 3}
    assert differences(stored, stored) == []
    assert differences(stored, {**stored, "success": False}) == [".success: False, expected True"]
    assert differences(stored, {**stored, "runs": [{"t": 1.0 + 1e-3, "reason": ""}]}) == \
        [".runs[0].t: 1.001, expected 1.0"]
    assert differences(stored, {**stored, "runs": [{"t": 1.0 + 1e-12, "reason": ""}]}) == []
    assert differences(stored, {"success": True, "runs": [], "n": 3}) == [".runs: 0 items, expected 1"]
    assert differences({"n": 1}, {"n": True}) == [".n: True, expected 1"]
