"""The results file of a campaign: every finished episode appended as it completes, so a campaign resumes.

One JSON object per line. The first line identifies the campaign (a digest of its episode function and
every spec, in order); every later line is one outcome, in order of completion, written and flushed to
disk when the episode ends. Opened again for the same campaign, the log gives back the finished outcomes,
and only the others need to run; a campaign that another one wrote (other arguments) is refused rather
than mixed in, unless ``fresh`` starts it over. A last line cut short (the machine lost mid-write) is
dropped (and so is anything after it).

Outcomes pass through JSON on their way in, so an outcome read back from the log and one just computed are
the same values (lists, not tuples), and a resumed campaign summarises exactly like an uninterrupted one.
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path
from typing import Any

from skilldsl.errors import UserError
from skilldsl.files.inputs import exists, problem, read_regular_file

FORMAT = "skilldsl-episode-log"
FORMAT_VERSION = 1
#: largest results file read back [bytes] (an outcome is a few kB: a million episodes)
MAX_RESULTS_BYTES = 4 * 2**30


class CampaignMismatch(UserError):
    """The results file holds another campaign's episodes."""


def campaign_digest(function_name: str, specs: list[dict[str, Any]]) -> str:
    """SHA-256 of the episode function's name and every spec, in order."""
    digest = hashlib.sha256(function_name.encode())
    for spec in specs:
        digest.update(b"\0" + json.dumps(spec, sort_keys=True).encode())
    return digest.hexdigest()


def as_json(outcome: dict[str, Any]) -> dict[str, Any]:
    """``outcome`` as it reads back from JSON."""
    return json.loads(json.dumps(outcome))


class EpisodeLog:
    """The results file at ``path`` for the campaign of ``specs`` run by ``function_name``.

    ``fresh`` discards what the file holds. Without a ``path`` nothing is kept and nothing resumes.
    """

    def __init__(self, path: str | Path | None, function_name: str, specs: list[dict[str, Any]],
                 fresh: bool = False):
        self.path = Path(path) if path is not None else None
        self.digest = campaign_digest(function_name, specs)
        self._specs = [as_json(spec) for spec in specs]
        self._finished: dict[int, dict[str, Any]] = {}
        self._file = None
        if self.path is not None:
            self._open(fresh)

    def finished(self) -> dict[int, dict[str, Any]]:
        """Outcomes already in the file, by campaign index."""
        return dict(self._finished)

    def append(self, outcome: dict[str, Any]) -> dict[str, Any]:
        """Record a finished episode; returns the outcome as the file holds it."""
        if self._file is None:
            return outcome
        stored = as_json(outcome)
        self._write(stored)
        self._finished[stored["index"]] = stored
        return stored

    def close(self) -> None:
        if self._file is not None:
            self._file.close()
            self._file = None

    def __enter__(self) -> EpisodeLog:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # -- the file ----------------------------------------------------------------------------------------------
    def _open(self, fresh: bool) -> None:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        data = _read(self.path) if exists(self.path) and not fresh else b""
        lines, good_bytes = _complete_lines(data)
        if not lines and b"\n" in data:
            raise CampaignMismatch("not a skilldsl results file; pass --fresh to overwrite it", str(self.path))
        if lines:
            self._check_header(lines[0])
            for line in lines[1:]:
                self._keep(line)
        self._file = open(self.path, "r+b" if lines else "wb")
        self._file.truncate(good_bytes)      # drop a line cut short
        self._file.seek(good_bytes)
        if not lines:
            self._write({"format": FORMAT, "format_version": FORMAT_VERSION, "campaign": self.digest,
                         "episodes": len(self._specs)})

    def _check_header(self, header: dict) -> None:
        if header.get("format") != FORMAT or header.get("format_version") != FORMAT_VERSION:
            raise CampaignMismatch("not a skilldsl results file; pass --fresh to overwrite it", str(self.path))
        if header.get("campaign") != self.digest:
            raise CampaignMismatch("holds the episodes of another campaign (other arguments or episodes); run "
                                   "with the same arguments to resume it, or pass --fresh to start over",
                                   str(self.path))

    def _keep(self, outcome: dict) -> None:
        index = outcome.get("index")
        if not isinstance(index, int) or not 0 <= index < len(self._specs) or outcome.get("spec") != self._specs[index]:
            raise CampaignMismatch(f"an outcome does not belong to this campaign (index {index!r}); pass --fresh "
                                   "to start over", str(self.path))
        self._finished[index] = outcome

    def _write(self, record: dict) -> None:
        self._file.write(json.dumps(record).encode() + b"\n")
        self._file.flush()
        os.fsync(self._file.fileno())


def _read(path: Path) -> bytes:
    try:
        return read_regular_file(path, MAX_RESULTS_BYTES)
    except OSError as error:
        raise UserError(problem(error, "results file"), str(path)) from None


def _complete_lines(data: bytes) -> tuple[list[dict], int]:
    """The records of the complete lines of ``data`` and how many bytes they span (a cut-short last line and
    anything after it are not counted)."""
    records, end = [], 0
    while True:
        newline = data.find(b"\n", end)
        if newline < 0:
            break
        try:
            records.append(json.loads(data[end:newline]))
        except ValueError:
            break
        end = newline + 1
    return records, end
