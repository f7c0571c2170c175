"""Recordings of a campaign's episodes (``skilldsl eval --record-failures`` / ``--record-all``).

Each episode records itself into its own folder (the spec's ``options["record"]``, read by
:func:`skilldsl.evaluation.episode.run_scored`), whatever it scores: a failure is known only at the end.
Afterwards :func:`keep_replays` keeps the folders asked for (the failures, or all), writes each one's replay
page and marks the outcome with it; :func:`replay_section` is the report's table of links to them.
Campaigns whose episodes do not go through ``run_scored`` record nothing and are listed without a link.
"""

from __future__ import annotations

import dataclasses
import os
import shutil
from pathlib import Path
from typing import Any

from skilldsl.replay.page import write_page
from skilldsl.replay.recording import MANIFEST, PAGE


def with_recording(specs: list, folder: str | Path) -> list:
    """``specs`` (EpisodeSpecs or their dicts) each told to record into ``folder/NNNN``, NNNN its index in
    the campaign."""
    folder = Path(folder).resolve()
    told = []
    for index, spec in enumerate(specs):
        record = str(folder / f"{index:04d}")
        if isinstance(spec, dict):
            told.append({**spec, "options": {**spec.get("options", {}), "record": record}})
        else:
            told.append(dataclasses.replace(spec, options={**spec.options, "record": record}))
    return told


def failed(outcome: dict[str, Any]) -> bool:
    """An episode that raised, crashed or did not succeed."""
    return outcome["status"] != "ok" or not outcome.get("success", True)


def keep_replays(outcomes: list[dict[str, Any]], only_failures: bool) -> list[dict[str, Any]]:
    """Drop the recordings not asked for, write a replay page into each kept one and set its outcome's
    ``replay`` to the page; returns the outcomes that were to be kept (with or without a recording)."""
    kept = []
    for outcome in outcomes:
        folder = outcome["spec"].get("options", {}).get("record")
        if folder is None:
            continue
        folder = Path(folder)
        if only_failures and not failed(outcome):
            shutil.rmtree(folder, ignore_errors=True)
            continue
        kept.append(outcome)
        if (folder / MANIFEST).is_file():
            outcome["replay"] = str(write_page(folder, folder / PAGE))
    return kept


def replay_section(kept: list[dict[str, Any]], report: str | Path, only_failures: bool) -> str:
    """Markdown: one row per kept episode (index, outcome, reason) linking to its page, relative to the
    folder of the ``report`` file."""
    title = "Replays of the failed episodes" if only_failures else "Replays of the episodes"
    if not kept:
        return f"\n## {title}\n\nNo episode failed.\n" if only_failures else f"\n## {title}\n\nNo episode.\n"
    lines = [f"\n## {title}\n", "| episode | outcome | reason | replay |", "|---|---|---|---|"]
    base = Path(report).resolve().parent
    for outcome in kept:
        result = "error" if outcome["status"] != "ok" else ("success" if outcome.get("success") else "failure")
        reason = (outcome.get("error") or outcome.get("reason") or "").replace("|", "\\|")
        page = outcome.get("replay")
        link = f"[{PAGE}]({Path(os.path.relpath(page, base)).as_posix()})" if page else "not recorded"
        lines.append(f"| {outcome['index']} | {result} | {reason} | {link} |")
    return "\n".join(lines) + "\n"
