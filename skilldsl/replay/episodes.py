"""Recordings of a campaign's episodes (``skilldsl eval --record-failures`` / ``--record-all``).

Each episode records itself into its own folder (the spec's ``options["record"]``, read by
:func:`skilldsl.evaluation.episode.run_scored`), whatever it scores: a failure is known only at the end.
Afterwards :func:`keep_replays` keeps the folders asked for (the failures, or all), writes each one's replay
page and marks the outcome with it; :func:`replay_section` is the report's table of links to them. An
episode that runs the tree many times (a peg-in-ring learning run) records each run in a folder of its own
and lists them in its outcome's ``recordings``; a run that cannot be recorded is listed without a link.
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


def replays(outcome: dict[str, Any]) -> list[dict[str, Any]]:
    """The runs of one outcome that may have a recording, each ``{"label", "success", "reason", "folder"}``:
    the episode itself, or for an episode of many runs of the tree (a peg-in-ring learning run and its trials)
    the ``recordings`` it lists (``folder`` None for a run that cannot be recorded)."""
    if outcome["status"] == "ok" and "recordings" in outcome:
        return outcome["recordings"]
    folder = outcome["spec"].get("options", {}).get("record")
    return [{"label": "", "success": not failed(outcome), "folder": folder,
             "reason": outcome.get("error") or outcome.get("reason") or ""}] if folder is not None else []


def keep_replays(outcomes: list[dict[str, Any]], only_failures: bool) -> list[dict[str, Any]]:
    """Drop the recordings not asked for, write a replay page into each kept one and set its ``replay`` to
    the page; returns the runs that were to be kept (with or without a recording), each with its outcome's
    ``index`` and ``status``."""
    kept = []
    for outcome in outcomes:
        for run in replays(outcome):
            folder = Path(run["folder"]) if run["folder"] is not None else None
            if only_failures and run["success"]:
                if folder is not None:
                    shutil.rmtree(folder, ignore_errors=True)
                continue
            kept.append({**run, "index": outcome["index"], "status": outcome["status"]})
            if folder is not None and (folder / MANIFEST).is_file():
                page = kept[-1]["replay"] = str(write_page(folder, folder / PAGE))
                (run if "recordings" in outcome else outcome)["replay"] = page
        if "recordings" in outcome:   # the episode's folder of runs, none of them kept
            _remove_if_empty(outcome["spec"].get("options", {}).get("record"))
    return kept


def _remove_if_empty(folder: str | None) -> None:
    if folder is not None and Path(folder).is_dir() and not any(Path(folder).iterdir()):
        Path(folder).rmdir()


def replay_section(kept: list[dict[str, Any]], report: str | Path, only_failures: bool) -> str:
    """Markdown: one row per kept run (episode index and run, outcome, reason) linking to its page, relative
    to the folder of the ``report`` file."""
    title = "Replays of the failed episodes" if only_failures else "Replays of the episodes"
    if not kept:
        return f"\n## {title}\n\nNo episode failed.\n" if only_failures else f"\n## {title}\n\nNo episode.\n"
    lines = [f"\n## {title}\n", "| episode | outcome | reason | replay |", "|---|---|---|---|"]
    base = Path(report).resolve().parent
    for run in kept:
        result = "error" if run["status"] != "ok" else ("success" if run["success"] else "failure")
        reason = run["reason"].replace("|", "\\|")
        page = run.get("replay")
        link = f"[{PAGE}]({Path(os.path.relpath(page, base)).as_posix()})" if page else "not recorded"
        episode = f"{run['index']} ({run['label']})" if run["label"] else f"{run['index']}"
        lines.append(f"| {episode} | {result} | {reason} | {link} |")
    return "\n".join(lines) + "\n"
