"""Development and test scene splits: disjoint, deterministic, the dev split is the scenes of earlier rounds."""

from __future__ import annotations

import pytest

from skilldsl.evaluation import Settings
from skilldsl.evaluation.splits import DEV_OFFSETS, TEST_SEED_BASE, scene_seed, split_of


def test_dev_seeds_are_the_scenes_earlier_rounds_developed_on():
    assert [scene_seed("dev", "random", 0, i) for i in (0, 49)] == [0, 49]
    assert scene_seed("dev", "disturbed", 0, 18) == 200_018
    assert scene_seed("dev", "generalisation", 1, 3) == 501_003
    assert scene_seed("dev", "variants", 0, 19) == 700_019          # the scenes campaign's variants


def test_test_seeds_never_meet_dev_seeds_and_are_reproducible():
    test = {scene_seed("test", s, base, i) for s in DEV_OFFSETS for base in range(3) for i in range(200)}
    dev = {scene_seed("dev", s, base, i) for s in DEV_OFFSETS for base in range(3) for i in range(200)}
    assert len(test) == len(DEV_OFFSETS) * 3 * 200 and not test & dev
    assert min(test) >= TEST_SEED_BASE > max(dev)
    assert {split_of(s) for s in test} == {"test"} and {split_of(s) for s in dev} == {"dev"}
    assert scene_seed("test", "random", 2, 5) == scene_seed("test", "random", 2, 5)


@pytest.mark.parametrize("split, scene_set", [("train", "random"), ("dev", "study")])
def test_unknown_split_or_scene_set_is_an_error(split, scene_set):
    with pytest.raises(ValueError):
        scene_seed(split, scene_set, 0, 0)


def test_campaigns_draw_their_random_scenes_from_the_split():
    from pathlib import Path

    from skilldsl.evaluation import Target
    from skilldsl.evaluation.generalisation import build as build_generalisation
    from skilldsl.evaluation.tasks import build as build_task

    task = Target(str(Path(__file__).resolve().parents[2] / "tasks" / "pour_drink.task"))
    for split in ("dev", "test"):
        settings = Settings(("dmp",), trials=2, scenes=2, disturbed=1, split=split)
        generalisation = {s.seed for s in build_generalisation(task, settings)}
        assert {split_of(seed) for seed in generalisation} == {split}
        scenes = {s.options["scene_name"] for s in build_task(task, settings) if s.options["scene_set"] != "study"}
        assert {split_of(int(name.removeprefix("random"))) for name in scenes} == {split}
    assert Settings(("dmp",)).split == "test"


def test_one_stream_campaigns_take_the_base_seed_in_dev_and_a_test_seed_in_test():
    from skilldsl.evaluation.splits import set_seed

    assert set_seed("dev", "wiping", 3) == 3
    assert set_seed("test", "wiping", 3) == set_seed("test", "wiping", 3) >= TEST_SEED_BASE
    assert len({set_seed("test", s, b) for s in ("wiping", "peg_ring") for b in range(3)}) == 6
    with pytest.raises(ValueError):
        set_seed("train", "wiping", 0)


def test_the_wiping_and_peg_campaigns_report_on_the_split_they_are_given():
    from pathlib import Path

    from skilldsl.assembly.campaign import build as build_peg
    from skilldsl.evaluation import Target
    from skilldsl.wiping.campaign import build as build_wiping

    tasks = Path(__file__).resolve().parents[2] / "tasks"
    wiping = {split: build_wiping(Target(str(tasks / "wipe_table.task")), Settings(("rdmp",), scenes=3, split=split))
              for split in ("dev", "test")}
    experiments, random = slice(0, 3), slice(3, None)
    assert [s.options for s in wiping["dev"][experiments]] == [s.options for s in wiping["test"][experiments]]
    assert {split_of(s.seed) for s in wiping["dev"][random]} == {"dev"}
    assert {split_of(s.seed) for s in wiping["test"][random]} == {"test"}
    assert wiping["dev"][random][0].options != wiping["test"][random][0].options
    peg = {split: build_peg(Target(str(tasks / "peg_ring.task")), Settings(("rdmp",), trials=5, split=split))
           for split in ("dev", "test")}
    assert {s["seed"] for s in peg["dev"]} == {0} and {split_of(s["seed"]) for s in peg["test"]} == {"test"}


def test_the_python_entry_points_of_wiping_and_peg_take_the_split_too(monkeypatch, tmp_path):
    import skilldsl.assembly.report as peg_report
    import skilldsl.evaluation
    from skilldsl.wiping.experiments import evaluate_wipe_table

    class Captured(Exception):
        pass

    seen = {}

    def capture_specs(specs, *args, **kwargs):
        seen["wiping"] = [s.seed for s in specs]
        raise Captured

    def capture_run(name, task, trials, seed, out):
        seen["peg"] = seed
        raise Captured

    monkeypatch.setattr(skilldsl.evaluation, "run_campaign", capture_specs)
    monkeypatch.setattr(peg_report, "learning_run", capture_run)
    with pytest.raises(Captured):
        evaluate_wipe_table(episodes=2, split="test", out_dir=tmp_path / "w")
    assert {split_of(s) for s in seen["wiping"][3:]} == {"test"} and seen["wiping"][0] == 0
    with pytest.raises(Captured):
        peg_report.evaluate_peg_ring(trials=2, split="test", out_dir=tmp_path / "p", campaigns=("bls",))
    assert split_of(seen["peg"]) == "test"
