"""A campaign served live (``skilldsl eval --live``): episodes done, the cells' rates so far, failures as they
come, each linking to its recording when ``--record-failures`` (or ``--record-all``) is on.

:class:`CampaignFeed` hears every outcome as :func:`skilldsl.evaluation.campaign.run_campaign` knows it
(``on_outcome``), in the process that runs the campaign, whatever the backend. The rates are the campaign's own
table (its ``summarise`` and ``render``, the report's markdown) of the outcomes so far, made in the server's
thread when someone watches. A recording is turned into its replay page when a viewer opens its link
(``/replay/C-I-K``: campaign C, episode I, run K): the folder is the episode's, written as it ended.
"""

from __future__ import annotations

import html
import re
import sys
from collections.abc import Callable
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

from skilldsl.replay.episodes import failed, replays
from skilldsl.replay.page import build_page
from skilldsl.replay.recording import MANIFEST


@dataclass
class _Campaign:
    name: str
    description: str
    total: int
    summarise: Callable[[list[dict]], dict]
    render: Callable[[dict], str]
    outcomes: list[dict[str, Any]] = field(default_factory=list)


class CampaignFeed:
    """The campaigns of one ``skilldsl eval`` as they run; a feed of :class:`~skilldsl.live.server.LiveServer`."""

    def __init__(self, title: str) -> None:
        self.title = title
        self.campaigns: list[_Campaign] = []
        self.version = 0
        self.ended = False
        self.watchers = 0
        self.on_change: Callable[[], None] | None = None
        self._report: tuple[int, list[str]] = (-1, [])

    # -- the campaign's thread ---------------------------------------------------------------------------------
    def begin(self, name: str, description: str, total: int, summarise, render) -> None:
        """A campaign of ``total`` episodes starts; its tables come from ``render(summarise(outcomes))``."""
        self.campaigns.append(_Campaign(name, description, total, summarise, render))
        self._changed()

    def on_outcome(self, outcome: dict[str, Any]) -> None:
        self.campaigns[-1].outcomes.append(outcome)
        self._changed()

    def close(self) -> None:
        self.ended = True
        self._changed()

    def _changed(self) -> None:
        self.version += 1
        if self.watchers and self.on_change is not None:
            self.on_change()

    # -- the server's thread -----------------------------------------------------------------------------------
    def cursor(self) -> int:
        return self.version

    def snapshot(self) -> tuple[dict[str, Any], int]:
        version = self.version
        return {"title": self.title, "ended": self.ended,
                "campaigns": [self._state(i, c) for i, c in enumerate(list(self.campaigns))]}, version

    def changes(self, since: int) -> tuple[dict[str, Any] | None, int]:
        if since == self.version:
            return None, since
        data, version = self.snapshot()
        return {"type": "update", **data}, version

    def replay(self, name: str) -> str | None:
        """The replay page of recording ``C-I-K`` (None: no such recording)."""
        match = re.fullmatch(r"(\d+)-(\d+)-(\d+)", name)
        if match is None:
            return None
        campaign, index, run = map(int, match.groups())
        if campaign >= len(self.campaigns):
            return None
        outcome = next((o for o in list(self.campaigns[campaign].outcomes) if o["index"] == index), None)
        runs = replays(outcome) if outcome is not None else []
        folder = runs[run]["folder"] if run < len(runs) else None
        if folder is None or not (Path(folder) / MANIFEST).is_file():
            return None
        return build_page(folder)

    def _state(self, number: int, campaign: _Campaign) -> dict[str, Any]:
        outcomes = list(campaign.outcomes)
        failures = []
        for outcome in outcomes:
            if not failed(outcome):
                continue
            failing = [(k, run) for k, run in enumerate(replays(outcome)) if not run["success"]] or [(0, None)]
            for k, run in failing:
                recorded = run is not None and run["folder"] is not None and (Path(run["folder"]) / MANIFEST).is_file()
                failures.append({"index": outcome["index"], "label": _label(outcome, run),
                                 "reason": _reason(outcome, run), "error": outcome["status"] != "ok",
                                 "replay": f"/replay/{number}-{outcome['index']}-{k}" if recorded else None})
        return {"name": campaign.name, "description": campaign.description, "total": campaign.total,
                "done": len(outcomes), "succeeded": sum(not failed(o) for o in outcomes),
                "errors": sum(o["status"] != "ok" for o in outcomes), "failures": failures,
                "report": self._rates(campaign, outcomes)}

    def _rates(self, campaign: _Campaign, outcomes: list[dict]) -> str:
        """The campaign's tables of ``outcomes`` as HTML ("" before the first outcome)."""
        if not outcomes:
            return ""
        try:
            markdown = campaign.render(campaign.summarise(outcomes))
        except Exception as error:  # noqa: BLE001 - a summary of a few outcomes may lack a group: say so, go on
            return f"<p>no table yet ({html.escape(type(error).__name__)}: {html.escape(str(error))})</p>"
        return markdown_html(markdown)


def _label(outcome: dict[str, Any], run: dict[str, Any] | None) -> str:
    spec = outcome["spec"]
    parts = [f"episode {outcome['index']}"]
    if run is not None and run.get("label"):
        parts.append(run["label"])
    parts += [str(v) for v in (spec.get("encoder"), spec.get("options", {}).get("variant")) if v]
    parts.append(f"seed {spec.get('seed', 0)}")
    return ", ".join(parts)


def _reason(outcome: dict[str, Any], run: dict[str, Any] | None) -> str:
    if outcome["status"] != "ok":
        return outcome.get("error") or "error"
    return (run or {}).get("reason") or outcome.get("first_failure") or outcome.get("reason") \
        or outcome.get("tree_reason") or "did not succeed"


def page() -> str:
    """The campaign page (its data comes over the WebSocket)."""
    assets = resources.files("skilldsl.live") / "assets"
    text = (assets / "campaign.html").read_text(encoding="utf-8")
    return text.replace("__JS__", (assets / "campaign.js").read_text(encoding="utf-8"), 1)


def markdown_html(markdown: str) -> str:
    """The few markdown constructs of a report (headings, tables, lists, paragraphs, bold, links) as HTML."""
    out: list[str] = []
    table: list[list[str]] = []

    def inline(text: str) -> str:
        text = html.escape(text.strip())
        text = re.sub(r"\*\*(.+?)\*\*", r"<b>\1</b>", text)
        return re.sub(r"\[([^\]]+)\]\([^)]+\)", r"\1", text)   # report-relative links lead nowhere here

    def flush_table() -> None:
        if table:
            head, *body = table
            rows = [f"<tr>{''.join(f'<th>{inline(c)}</th>' for c in head)}</tr>"]
            rows += [f"<tr>{''.join(f'<td>{inline(c)}</td>' for c in row)}</tr>" for row in body]
            out.append(f"<table>{''.join(rows)}</table>")
            table.clear()

    for line in markdown.splitlines():
        if line.startswith("|"):
            cells = [c for c in line.strip().strip("|").split("|")]
            if not all(re.fullmatch(r"\s*:?-+:?\s*", c) for c in cells):
                table.append(cells)
            continue
        flush_table()
        heading = re.match(r"(#{1,4})\s+(.*)", line)
        if heading:
            level = len(heading.group(1)) + 1
            out.append(f"<h{level}>{inline(heading.group(2))}</h{level}>")
        elif line.startswith(("- ", "* ")):
            out.append(f"<li>{inline(line[2:])}</li>")
        elif line.strip():
            out.append(f"<p>{inline(line)}</p>")
    flush_table()
    return "\n".join(out)




class CampaignPage:
    """The page of ``skilldsl eval --live``: served (its URL printed on stderr) when the first campaign begins,
    so that the command's mistakes and the models' training come first; ``wait``: that first campaign starts once
    a viewer has connected. :meth:`close` tells the viewers the end. The recordings' links work while it runs;
    afterwards the report links them."""

    def __init__(self, title: str, port: int = 0, wait: bool = False) -> None:
        from skilldsl.live.server import LiveServer

        self.feed = CampaignFeed(title)
        self.server = LiveServer(self.feed, page, port, routes={"/replay": self.feed.replay})
        self.wait = wait
        self.started = False

    def begin(self, name: str, description: str, total: int, summarise, render) -> None:
        if not self.started:
            self.started = True
            self.server.start()
            print(f"live page: {self.server.url}" + (" (waiting for a viewer)" if self.wait else ""),
                  file=sys.stderr, flush=True)
            if self.wait:
                self.server.wait_for_viewer()
        self.feed.begin(name, description, total, summarise, render)

    def on_outcome(self, outcome: dict[str, Any]) -> None:
        self.feed.on_outcome(outcome)

    def close(self) -> None:
        if self.started:
            self.feed.close()
            self.server.close()
