"""The campaign runner: determinism, parallel == serial, order, and isolation of failing episodes."""

from __future__ import annotations

import fake_episodes
import pytest

from skilldsl.evaluation import EpisodeSpec, run_campaign


def _specs(n: int, **options) -> list[EpisodeSpec]:
    return [EpisodeSpec("fake", encoder=f"enc{i % 2}", seed=i, options={**options, "delay": n - i})
            for i in range(n)]


def _strip(outcomes: list[dict]) -> list[dict]:
    """Outcomes without their wall times (the only field allowed to differ between runs)."""
    return [{k: v for k, v in o.items() if k != "wall_time"} for o in outcomes]


def test_serial_campaign_is_deterministic_and_in_spec_order():
    first = run_campaign(_specs(6), fake_episodes.noisy, progress=False)
    second = run_campaign(_specs(6), fake_episodes.noisy, progress=False)
    assert _strip(first) == _strip(second)
    assert [o["index"] for o in first] == list(range(6))
    assert [o["spec"]["seed"] for o in first] == list(range(6))
    assert all(o["status"] == "ok" and o["error"] is None for o in first)
    # each outcome is the episode's own result, independent of the others
    assert first[3]["value"] == fake_episodes.noisy(EpisodeSpec("fake", encoder="enc1", seed=3).to_dict())["value"]


def test_parallel_campaign_equals_serial_even_when_completing_out_of_order():
    specs = _specs(6)
    serial = run_campaign(specs, fake_episodes.slow_first, progress=False)
    parallel = run_campaign(specs, fake_episodes.slow_first, workers=2, progress=False)
    assert _strip(parallel) == _strip(serial)


def test_an_exception_is_an_error_outcome_not_a_crash():
    outcomes = run_campaign(_specs(5), fake_episodes.raising, progress=False)
    errors = [o["spec"]["seed"] for o in outcomes if o["status"] == "error"]
    assert errors == [0, 3]
    assert "ValueError: bad seed 3" in outcomes[3]["error"]
    assert outcomes[1]["status"] == "ok" and "value" in outcomes[1]
    assert "value" not in outcomes[0]


def test_a_dying_worker_is_recorded_and_the_other_episodes_still_run():
    specs = _specs(5)
    outcomes = run_campaign(specs, fake_episodes.dying, workers=2, progress=False)
    assert [o["index"] for o in outcomes] == list(range(5))
    assert outcomes[2]["status"] == "error" and "worker crashed" in outcomes[2]["error"]
    expected = _strip(run_campaign([s for s in specs if s.seed != 2], fake_episodes.noisy, progress=False))
    kept = [o for o in _strip(outcomes) if o["spec"]["seed"] != 2]
    assert [{k: v for k, v in o.items() if k != "index"} for o in kept] == \
        [{k: v for k, v in o.items() if k != "index"} for o in expected]


def test_a_result_that_is_not_json_is_an_error():
    [outcome] = run_campaign(_specs(1), fake_episodes.not_json, progress=False)
    assert outcome["status"] == "error" and "not JSON serializable" in outcome["error"]


def test_spec_round_trips_through_a_dict():
    spec = EpisodeSpec("task", "tasks/x.task", {"name": "s"}, "gmr", 7, {"a": [1, 2]})
    assert EpisodeSpec.from_dict(spec.to_dict()) == spec


@pytest.mark.parametrize("workers", [0, 1])
def test_an_empty_campaign_has_no_outcomes(workers):
    assert run_campaign([], fake_episodes.noisy, workers=workers, progress=False) == []
