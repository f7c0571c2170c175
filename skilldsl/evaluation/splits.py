"""Development and test scenes: tune on the one, report on the other.

Every random scene of a campaign is drawn from a seed (:func:`skilldsl.sim.scene.random_scene`). The seeds
of a *split* never meet those of the other:

* ``dev``: the scenes the first two rounds developed and tuned on (random scenes ``1000 s + i``, disturbed
  scenes ``200000 + 1000 s + i``, generalisation scenes ``500000 + 1000 s + i``, variants of a task's own scene
  ``700000 + 1000 s + i`` for base seed ``s``; teaching scenes are 900000 and above). Use them
  to look for failures, to tune and to check fixes.
* ``test``: scenes used only to report: seeds at or above 2**31 (the dev seeds stay below it), drawn from a
  hash of the scene set, base seed and index, so no dev seed can ever name a test scene.

Campaigns that draw a whole set from one seed (wiping, peg-in-ring) take :func:`set_seed` instead.

``skilldsl eval --split dev|test`` picks one (``test`` by default: reports are made on test scenes); every
report says which split it ran on.
"""

from __future__ import annotations

import hashlib

SPLITS = ("dev", "test")
DEFAULT_SPLIT = "test"
#: first seed of each scene set in the dev split (per base seed, 1000 scenes apart)
DEV_OFFSETS = {"random": 0, "disturbed": 200_000, "generalisation": 500_000, "variants": 700_000}
#: every test seed is at least this; every dev seed is below it
TEST_SEED_BASE = 2**31


def scene_seed(split: str, scene_set: str, base_seed: int, index: int) -> int:
    """The seed of scene ``index`` of ``scene_set`` (random, disturbed, generalisation) in ``split``."""
    _check_split(split)
    if scene_set not in DEV_OFFSETS:
        raise ValueError(f"unknown scene set {scene_set!r} (sets: {', '.join(DEV_OFFSETS)})")
    if split == "dev":
        return DEV_OFFSETS[scene_set] + 1000 * base_seed + index
    return _test_seed(f"test/{scene_set}/{base_seed}/{index}")


def set_seed(split: str, scene_set: str, base_seed: int) -> int:
    """The one seed of a campaign that draws a whole set from a single stream (the wiping task's random
    episodes, the peg-in-ring start offsets): ``base_seed`` itself in ``dev`` (what development used), a
    seed at or above 2**31 made from a hash of ``scene_set`` and ``base_seed`` in ``test``."""
    _check_split(split)
    return base_seed if split == "dev" else _test_seed(f"test/{scene_set}/{base_seed}")


def _check_split(split: str) -> None:
    if split not in SPLITS:
        raise ValueError(f"unknown scene split {split!r} (splits: {', '.join(SPLITS)})")


def _test_seed(key: str) -> int:
    """A test-split seed (at or above 2**31) from a hash of ``key``."""
    digest = hashlib.sha256(key.encode()).digest()
    return TEST_SEED_BASE + (int.from_bytes(digest[:8], "big") % TEST_SEED_BASE)


def split_of(seed: int) -> str:
    """Which split a scene seed belongs to."""
    return "test" if seed >= TEST_SEED_BASE else "dev"
