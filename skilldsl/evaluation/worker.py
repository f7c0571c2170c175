"""One episode where it runs (this process, a pool worker, a Ray worker): single-threaded, and never raising.

:func:`run_episode` turns whatever the episode function does into an outcome dict (an exception becomes
``status: "error"`` with the message and where it was raised); :func:`crash_outcome` is the outcome of an
episode whose process died. Every backend of :mod:`~skilldsl.evaluation.campaign` runs episodes through them,
so an outcome does not depend on where it ran.
"""

from __future__ import annotations

import json
import time
import traceback
from collections.abc import Callable
from typing import Any

#: an episode: a picklable top-level function of a spec dict -> JSON-able outcome dict
EpisodeFunction = Callable[[dict[str, Any]], dict[str, Any]]


def run_episode(function: EpisodeFunction, spec: dict[str, Any], index: int) -> dict[str, Any]:
    """Run one episode, single-threaded (:mod:`~skilldsl.evaluation.threads`), and wrap its result: never
    raises for an exception inside the episode."""
    from skilldsl.evaluation.threads import one_thread

    started = time.perf_counter()
    try:
        with one_thread():
            result = function(spec)
        if not isinstance(result, dict):
            raise TypeError(f"an episode must return a dict, got {type(result).__name__}")
        json.dumps(result)  # JSON-able or an error now, not when the report is written
        outcome: dict[str, Any] = {"status": "ok", "error": None, **result}
    except Exception as error:  # noqa: BLE001 - isolating episodes is the point
        frames = traceback.extract_tb(error.__traceback__)
        where = f" (at {frames[-1].filename.rsplit('/', 1)[-1]}:{frames[-1].lineno})" if frames else ""
        outcome = {"status": "error", "error": f"{type(error).__name__}: {error}{where}"}
    outcome.update(index=index, spec=spec, wall_time=round(time.perf_counter() - started, 4))
    return outcome


def crash_outcome(spec: dict[str, Any], index: int, detail: str) -> dict[str, Any]:
    """The outcome of an episode whose process died (twice: every backend runs it again once first)."""
    return {"status": "error", "error": f"worker crashed: {detail}", "index": index, "spec": spec,
            "wall_time": 0.0}
