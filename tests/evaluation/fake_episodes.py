"""Cheap episode functions for the campaign framework tests (importable by worker processes by name)."""

from __future__ import annotations

import os
import time

import numpy as np


def noisy(spec: dict) -> dict:
    """A deterministic function of the spec: draws from a generator seeded by it."""
    rng = np.random.default_rng([spec["seed"], len(spec["kind"])])
    return {"value": float(rng.random()), "draws": rng.integers(0, 100, 3).tolist(), "encoder": spec["encoder"]}


def slow_first(spec: dict) -> dict:
    """Earlier seeds take longer, so a pool completes them out of order."""
    time.sleep(0.05 * spec["options"]["delay"])
    return noisy(spec)


def raising(spec: dict) -> dict:
    """Raises for seeds divisible by three."""
    if spec["seed"] % 3 == 0:
        raise ValueError(f"bad seed {spec['seed']}")
    return noisy(spec)


def dying(spec: dict) -> dict:
    """Kills its own process (as a segfault in a native library would) for seed 2."""
    if spec["seed"] == 2:
        os._exit(3)
    return noisy(spec)


def not_json(spec: dict) -> dict:
    return {"value": {1, 2}}
