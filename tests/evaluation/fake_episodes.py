"""Cheap episode functions for the campaign framework tests (importable by worker processes by name)."""

from __future__ import annotations

import os
import signal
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


def _first_time(marker: str) -> bool:
    """True the first time it is asked about ``marker`` (a file path), on any process of this machine."""
    try:
        with open(marker, "x"):
            return True
    except FileExistsError:
        return False


def killed(spec: dict) -> dict:
    """Killed mid-episode (SIGKILL, as the OOM killer does): ``options["kill"]`` ``"always"``, or ``"once"``
    (only the first run, marked by the file ``options["marker"]``); else :func:`noisy`."""
    kill = spec["options"].get("kill")
    if kill == "always" or (kill == "once" and _first_time(spec["options"]["marker"])):
        time.sleep(0.1)
        os.kill(os.getpid(), signal.SIGKILL)
    return noisy(spec)


def interrupted_once(spec: dict) -> dict:
    """Ctrl-C during the episode with seed ``options["stop_at"]`` the first time (marker file
    ``options["marker"]``); every run is counted in the file ``options["calls"]``."""
    with open(spec["options"]["calls"], "a") as calls:
        calls.write(f"{spec['seed']}\n")
    if spec["seed"] == spec["options"]["stop_at"] and _first_time(spec["options"]["marker"]):
        raise KeyboardInterrupt
    return noisy(spec)


def reads_task(spec: dict) -> dict:
    """The text of the spec's task file, and whether it was read at the path the campaign was given (whose
    SHA-256 is ``options["given_path_sha"]``, a digest so that no backend takes it for a path)."""
    import hashlib

    read_at = hashlib.sha256(os.path.realpath(spec["task"]).encode()).hexdigest()
    with open(spec["task"]) as file:
        return {"text": file.read(), "read_at_given_path": read_at == spec["options"]["given_path_sha"]}


def held(spec: dict) -> dict:
    """:func:`noisy`, counting every run in the file ``options["runs"]`` (one line per start, on any process
    of this machine); with ``options["release"]`` it first waits (at most a minute) until that file exists
    (a path that does not exist when the campaign starts, so that no backend ships it as one of its files)."""
    with open(spec["options"]["runs"], "a") as runs:
        runs.write(f"{spec['seed']}\n")
    release = spec["options"].get("release")
    deadline = time.monotonic() + 60
    while release and not os.path.exists(release):
        if time.monotonic() > deadline:
            raise TimeoutError(f"{release} was not created within a minute")
        time.sleep(0.05)
    return noisy(spec)
