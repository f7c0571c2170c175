"""The peg-in-ring campaign across base seeds: one learning run per variant and base seed (``eval --seeds``), and
a report whose figures across seeds are those computed here from the trials, independently."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import stats

from skilldsl.assembly import campaign as peg
from skilldsl.cli import main
from skilldsl.evaluation import Settings, Target
from skilldsl.evaluation.campaign import build_specs
from skilldsl.evaluation.rates import fraction
from skilldsl.evaluation.splits import set_seed
from skilldsl.shipped import TASKS

TASK = str(TASKS / "peg_ring.task")


def test_seeds_build_one_run_per_variant_and_base_seed_on_the_split():
    specs = build_specs(peg.CAMPAIGN, Target(TASK), Settings((), trials=3, seeds=(0, 3), split="test"))
    assert [(s["variant"], s["base_seed"]) for s in specs] == \
        [(v, b) for b in (0, 3) for v in ("bls", "bls_frozen", "spiral")]
    assert {s["base_seed"]: s["seed"] for s in specs} == {b: set_seed("test", "peg_ring", b) for b in (0, 3)}
    # without --seeds: the base seed alone, as before
    assert [s["base_seed"] for s in build_specs(peg.CAMPAIGN, Target(TASK), Settings((), seed=5))] == [5] * 3


def test_a_campaign_that_reports_one_seed_refuses_several():
    from skilldsl.evaluation import campaigns

    with pytest.raises(ValueError, match="run it with --seed, not --seeds"):
        build_specs(campaigns()["task"], Target(str(TASKS / "pour_drink.task")), Settings(("dmp",), seeds=(0, 1)))


def _run(variant: str, base_seed: int, attempts: list[int], inserted: list[bool], far: float) -> dict:
    trials = [{"trial": i, "start_offset": [0.003, 0.0], "attempts": a, "success": ok, "points": [[0.0, 0.0]],
               "sim_time": 5.0, "wall_time": 1.0, "status": "SUCCESS" if ok else "FAILURE",
               "estimates": [[0.0, 0.0], [far, 0.0]], "fallback": [False, a > 5], "insertions": a + 1}
              for i, (a, ok) in enumerate(zip(attempts, inserted, strict=True))]
    return {"variant": variant, "task": TASK, "seed": 1000 + base_seed, "base_seed": base_seed, "trials": trials}


def test_the_report_across_seeds_is_the_statistics_of_the_runs():
    rng = np.random.default_rng(4)
    runs = {b: (list(rng.integers(0, 9, 40)), list(rng.random(40) > 0.05)) for b in (0, 1, 2)}
    outcomes = [_run("bls", b, a, ok, 0.001 * (b + 3)) for b, (a, ok) in runs.items()]
    summary = peg.summarise(outcomes)
    bls = summary["bls"]
    assert [r["base_seed"] for r in bls["runs"]] == [0, 1, 2]
    after = [np.mean(a[20:]) for a, _ in runs.values()]
    first = [np.mean(a[:20]) for a, _ in runs.values()]
    for run, a, f in zip(bls["runs"], after, first, strict=True):
        assert run["mean_attempts_after_20"] == pytest.approx(a) and run["mean_attempts_first_20"] == pytest.approx(f)
        low, high = run["after_20_interval"]
        assert low <= run["mean_attempts_after_20"] <= high
    across = bls["across_seeds"]
    assert across["after_20"]["mean"] == pytest.approx(np.mean(after))
    assert across["after_20"]["std"] == pytest.approx(np.std(after, ddof=1))
    reference = stats.t.interval(0.95, 2, loc=np.mean(after), scale=stats.sem(after))
    assert (across["after_20"]["low"], across["after_20"]["high"]) == pytest.approx(reference)
    assert across["worst_seed"] == int(np.argmax(after))
    k = sum(sum(ok) for _, ok in runs.values())
    assert (across["inserted"], across["trials"]) == (k, 120)
    assert across["farthest_estimate"] == pytest.approx(0.005)
    assert across["fallback_trials"] == sum(sum(x > 5 for x in a) for a, _ in runs.values())
    text = peg.render(summary)
    assert "| bls, base seed 2 |" in text and "## Across base seeds" in text
    assert f"| bls | 0,1,2 | {np.mean(after):.2f} [{reference[0]:.2f}, {reference[1]:.2f}] |" in text
    assert fraction(k, 120) in text and "5.00 mm" in text
    assert [(r.cell, r.successes, r.trials) for r in peg.rates(summary)] == [("bls/inserted", k, 120)]


@pytest.mark.parametrize("extra, message", [
    (["--seeds", "0,1", "--seed", "2"], "not allowed with argument"),
    (["--seeds", "0,x"], "expected comma-separated whole numbers"),
    (["--seeds", "1,1"], "a base seed is listed twice"),
])
def test_bad_seed_lists_exit_2(tmp_path, capsys, extra, message):
    assert main(["eval", TASK, "--out", str(tmp_path), *extra]) == 2
    assert message in capsys.readouterr().err


def test_seeds_for_a_campaign_of_one_seed_exit_2(tmp_path, capsys):
    code = main(["eval", str(TASKS / "pour_drink.task"), "--campaign", "task", "--seeds", "0,1", "--scenes", "0",
                 "--disturbed", "0", "--out", str(tmp_path)])
    assert code == 2 and "campaign task: its report is of one base seed" in capsys.readouterr().err


def test_the_recorded_command_keeps_the_seeds():
    import shlex

    from skilldsl.cli import build_parser
    from skilldsl.cli.eval import canonical_command

    parser = build_parser()
    given = parser.parse_args(["eval", TASK, "--seeds", "0,1,2,3,4", "--split", "dev", "--trials", "40"])
    settings = Settings((), given.trials, given.scenes, given.seed, given.max_time, given.disturbed, given.split,
                        given.seeds)
    command = canonical_command(given, settings)
    assert "--seeds 0,1,2,3,4" in shlex.join(command) and "--seed " not in shlex.join(command)
    again = parser.parse_args(shlex.split(shlex.join(command)))
    assert again.seeds == (0, 1, 2, 3, 4) and again.split == "dev" and again.trials == 40
