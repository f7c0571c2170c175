"""Rates with Wilson intervals, Holm-corrected Fisher comparisons, and ``skilldsl eval --compare``."""

from __future__ import annotations

import json
import math

import pytest
from test_cli_eval import probe  # noqa: F401 - the fixture

from skilldsl.cli import main
from skilldsl.evaluation.rates import Rate, compare, fraction, holm, wilson


def _wilson_by_hand(k: int, n: int, z: float = 1.959963984540054) -> tuple[float, float]:
    """Wilson's score interval from its closed form (Wilson 1927), independent of scipy."""
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return centre - half, centre + half


@pytest.mark.parametrize("k, n", [(0, 4), (1, 1), (3, 4), (46, 50), (49, 50), (50, 50), (98, 100)])
def test_the_wilson_interval_is_the_closed_form(k, n):
    low, high = wilson(k, n)
    expected = _wilson_by_hand(k, n)
    assert low == pytest.approx(max(0.0, expected[0]), abs=1e-9) and high == pytest.approx(min(1.0, expected[1]),
                                                                                          abs=1e-9)
    assert low <= k / n <= high


def test_the_text_rounds_the_interval_outwards():
    low, high = wilson(49, 50)
    assert fraction(49, 50) == f"49/50 (98%, {math.floor(100 * low)}-{math.ceil(100 * high)}%)"
    assert fraction(49, 50) == "49/50 (98%, 89-100%)"
    assert fraction(0, 0) == "-" and Rate("x", 0, 0).value is None


def test_holm_rejects_step_down():
    # the smallest p against level/3, the next against level/2, then stop at the first that holds
    assert holm({"a": 0.01, "b": 0.02, "c": 0.5}, 0.05) == {"a", "b"}
    assert holm({"a": 0.02, "b": 0.02, "c": 0.02}, 0.05) == set()     # 0.02 > 0.05 / 3
    assert holm({}, 0.05) == set()


def test_compare_finds_a_real_difference_and_not_noise():
    published = [Rate("random/dmp/TSR", 50, 50), Rate("random/gmr/TSR", 46, 50), Rate("study/dmp/TSR", 4, 4)]
    same = [Rate("random/dmp/TSR", 49, 50), Rate("random/gmr/TSR", 48, 50), Rate("study/dmp/TSR", 3, 4)]
    assert not any(c.differs for c in compare(published, same))
    worse = [Rate("random/dmp/TSR", 35, 50), *same[1:], Rate("new/cell", 1, 2)]
    result = {c.cell: c for c in compare(published, worse)}
    assert result["random/dmp/TSR"].differs and result["random/dmp/TSR"].p_value < 0.001
    assert not result["random/gmr/TSR"].differs
    assert result["new/cell"].published is None and result["new/cell"].p_value is None
    assert list(result) == ["random/dmp/TSR", "random/gmr/TSR", "study/dmp/TSR", "new/cell"]


def test_rate_round_trips_through_its_dict():
    rate = Rate("pick/dmp", 47, 50)
    data = rate.to_dict()
    assert Rate.from_dict(data) == rate and data["rate"] == 0.94
    assert data["interval"] == [round(b, 4) for b in wilson(47, 50)]


def _eval(probe_task, out, *extra):
    return main(["eval", str(probe_task), "--encoders", "dmp", "--trials", "1", "--out", str(out), "--no-progress",
                 *extra])


def test_eval_compare_prints_each_cell_and_fails_on_a_difference(probe, tmp_path, capsys):  # noqa: F811
    assert _eval(probe, tmp_path / "first") == 0
    published = tmp_path / "first" / "generalisation.json"
    capsys.readouterr()
    assert _eval(probe, tmp_path / "again", "--compare", str(published)) == 0
    out = capsys.readouterr().out
    assert "| reach/dmp | 1/1 (100%, 20-100%) | 1/1 (100%, 20-100%) | 1 | same within noise |" in out
    report = json.loads((tmp_path / "again" / "generalisation.json").read_text())
    assert report["comparison"]["cells"][0]["differs"] is False

    # a published 0 in 60 against the new 1 in 1 is beyond noise: the command says so and exits 1
    document = json.loads(published.read_text())
    document["rates"] = [Rate("reach/dmp", 0, 60).to_dict()]
    published.write_text(json.dumps(document))
    assert _eval(probe, tmp_path / "third", "--compare", str(published)) == 1
    captured = capsys.readouterr()
    assert "| reach/dmp | 0/60 (0%, 0-7%) | 1/1 (100%, 20-100%) |" in captured.out and "DIFFERS" in captured.out
    assert "1 rate(s) differ from the published report(s) beyond noise" in captured.err


@pytest.mark.parametrize("content, message", [
    (None, "no such report"), ("{not json", "not a report's JSON"), ('{"rates": []}', "not a campaign report"),
    ('{"campaign": "task", "rates": []}', "a report of campaign 'task', which this command does not run")])
def test_eval_compare_refuses_a_bad_report_before_any_episode(probe, tmp_path, capsys, content, message):  # noqa: F811
    report = tmp_path / "report.json"
    if content is not None:
        report.write_text(content)
    assert _eval(probe, tmp_path / "out", "--compare", str(report)) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err and not (tmp_path / "out").exists()
