"""Where a campaign's numbers come from: the command that regenerates them, the commit and the machine.

Every report ``skilldsl eval`` writes starts with :func:`provenance_markdown` and its JSON carries
:func:`provenance`, so a number quoted in docs/ can always be traced to the code and settings that gave it
(and re-run). The command is written with every setting explicit, so a later change of a default does not
change what it means.
"""

from __future__ import annotations

import os
import platform
import shlex
import subprocess
import sys
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

#: the source checkout this package runs from (its git commit identifies the code)
SOURCE_ROOT = Path(__file__).resolve().parents[2]


def commit() -> str:
    """``git describe``-like identity of the running code: the commit hash, ``+dirty`` when tracked files
    differ from it; ``unknown`` outside a git checkout (an installed wheel)."""
    def git(*args: str) -> str | None:
        try:
            done = subprocess.run(["git", "-C", str(SOURCE_ROOT), *args], capture_output=True, text=True,
                                  timeout=10, check=False)
        except (OSError, subprocess.TimeoutExpired):
            return None
        return done.stdout.strip() if done.returncode == 0 else None

    if not (SOURCE_ROOT / "pyproject.toml").is_file():   # an installed package, not a source checkout
        return "unknown"
    head = git("rev-parse", "HEAD")
    if not head:
        return "unknown"
    dirty = git("status", "--porcelain", "--untracked-files=no")
    return head + ("+dirty" if dirty else "")


def machine() -> dict[str, Any]:
    """The facts of this machine that bear on timings: CPU model, cores, memory, OS, Python."""
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    memory_gib = None
    try:
        memory_gib = round(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2**30, 1)
    except (ValueError, OSError, AttributeError):
        pass
    return {"cpu": cpu, "cores": os.cpu_count(), "memory_gib": memory_gib, "os": platform.platform(),
            "python": sys.version.split()[0]}


def provenance(command: list[str]) -> dict[str, Any]:
    """JSON-able record of a run: ``command`` (argv, without the program name), commit, machine, UTC date."""
    return {"command": "skilldsl " + shlex.join(command), "commit": commit(), "machine": machine(),
            "date": datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC")}


def provenance_markdown(record: dict[str, Any]) -> str:
    """The header of a report: how to regenerate it and where it was made."""
    m = record["machine"]
    memory = f", {m['memory_gib']} GiB" if m.get("memory_gib") else ""
    return (f"Regenerate with:\n\n```\n{record['command']}\n```\n\n"
            f"Commit {record['commit']}, {record['date']}; machine: {m['cpu']}, {m['cores']} cores{memory}, "
            f"{m['os']}, Python {m['python']}.\n")
