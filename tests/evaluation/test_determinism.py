"""Deterministic campaigns: every episode single-threaded wherever it runs, and task-campaign seeds that belong
to the scene, not to its place in the campaign."""

from __future__ import annotations

import os
import sys

from threadpoolctl import threadpool_info

from skilldsl.evaluation import tasks
from skilldsl.evaluation.campaign import Settings, Target
from skilldsl.evaluation.threads import THREAD_ENV
from skilldsl.evaluation.worker import run_episode


def thread_counts(spec: dict) -> dict:
    torch = sys.modules.get("torch")      # pinned when loaded (other tests load it; importing it here is slow)
    return {"pools": sorted({pool["num_threads"] for pool in threadpool_info()}),
            "torch": torch.get_num_threads() if torch is not None else 1,
            "env": [os.environ.get(name) for name in THREAD_ENV]}


def test_an_episode_in_this_process_runs_single_threaded_and_the_settings_come_back():
    before = {pool["filepath"]: pool["num_threads"] for pool in threadpool_info()}
    env_before = [os.environ.get(name) for name in THREAD_ENV]
    outcome = run_episode(thread_counts, {"seed": 0}, 0)
    assert outcome["status"] == "ok", outcome["error"]
    assert outcome["pools"] == [1] and outcome["torch"] == 1 and outcome["env"] == ["1"] * len(THREAD_ENV)
    after = {pool["filepath"]: pool["num_threads"] for pool in threadpool_info()}
    assert {path: after[path] for path in before} == before
    assert [os.environ.get(name) for name in THREAD_ENV] == env_before


def _by_scene(settings: Settings) -> dict[tuple, tuple]:
    specs = tasks.build(Target("tasks/pour_drink.task"), settings)
    return {(s.options["variant"], s.encoder, s.options["scene_set"], s.options["scene_name"]):
            (s.scene, s.seed, s.options["disturbances"]) for s in specs}


def test_a_small_task_campaign_runs_its_scenes_as_the_large_one_does():
    small = _by_scene(Settings(("dmp", "gmr"), scenes=1, disturbed=2))
    large = _by_scene(Settings(("dmp", "gmr"), scenes=5, disturbed=20))
    assert len(small) == 2 * 2 * (4 + 1 + 2) and len(large) == 2 * 2 * (4 + 5 + 20)
    assert all(large[key] == value for key, value in small.items())        # same scenes, seeds, disturbances
    seeds = {key[2:]: value[1] for key, value in large.items()}
    assert len(set(seeds.values())) == len(seeds)                           # one seed per scene...
    assert all(value[1] == seeds[key[2:]] for key, value in large.items())  # ... for every encoder and variant
    other = _by_scene(Settings(("dmp",), scenes=1, disturbed=0, seed=1))
    assert {v[1] for v in other.values()}.isdisjoint(seeds.values())         # --seed changes them


def test_one_thread_pins_opencv_and_restores_it():
    import cv2

    from skilldsl.evaluation.threads import one_thread

    cv2.setNumThreads(2)
    with one_thread():
        assert cv2.getNumThreads() == 1
    assert cv2.getNumThreads() == 2
