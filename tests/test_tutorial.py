"""docs/tutorial.md, run as written: every file it shows is written where it says, every ``$`` command runs (in
order, in a new folder) and exits 0, and what it shows a command printing is what the command prints (lines with
measured figures -- durations, wall times -- up to their first figure)."""

from __future__ import annotations

import re
import shlex
import subprocess
import sys
from pathlib import Path

TUTORIAL = Path(__file__).resolve().parents[1] / "docs" / "tutorial.md"
BLOCK = re.compile(r"^```(?P<info>[^\n]*)\n(?P<body>.*?)^```$", re.S | re.M)
#: what a command measures (durations, wall times, rates): not compared, being physics and load
FIGURE = re.compile(r"\d+\.\d+|\d+/\d+")


def steps(text: str):
    """("file", path, content) and ("run", command, shown output lines) in the page's order."""
    for block in BLOCK.finditer(text):
        info, body = block["info"].split(), block["body"]
        target = next((word.split("=", 1)[1] for word in info if word.startswith("file=")), None)
        if target is not None:
            yield "file", target, body
        elif info[:1] == ["console"]:
            command, shown = None, []
            for line in body.splitlines():
                if line.startswith("$ "):
                    if command is not None:
                        yield "run", command, shown
                    command, shown = line[2:], []
                elif line.strip() and line.strip() != "...":
                    shown.append(line)
            if command is not None:
                yield "run", command, shown


def _expected(line: str) -> str:
    """What must appear of a shown output line: all of it, or the words before its first measured figure (a
    decimal, a rate k/n)."""
    found = FIGURE.search(line)
    return " ".join((line[: found.start()] if found else line).split())


def test_the_page_has_every_step_of_the_issue():
    kinds = [(kind, what.split()[:3] if kind == "run" else what) for kind, what, _ in steps(TUTORIAL.read_text())]
    commands = [" ".join(what) for kind, what in kinds if kind == "run"]
    for needed in ("skilldsl init", "skilldsl demos generate", "skilldsl train skills/stack", "skilldsl run",
                   "skilldsl eval skills/stack"):
        assert any(c.startswith(needed) for c in commands), needed
    assert ("file", "skills/stack/teaching.yaml") in kinds and ("file", "tasks/scenes/stack_cup.yaml") in kinds


def test_the_tutorial_runs_as_written(tmp_path):
    cwd = tmp_path
    for kind, what, body in steps(TUTORIAL.read_text()):
        if kind == "file":
            path = cwd / what
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(body)
            continue
        argv = shlex.split(what)
        if argv[0] == "cd":
            cwd = cwd / argv[1]
            continue
        assert argv[0] == "skilldsl", what
        done = subprocess.run([sys.executable, "-m", "skilldsl.cli", *argv[1:]], cwd=cwd, capture_output=True,
                              text=True, timeout=600)
        assert done.returncode == 0, f"$ {what}\n{done.stdout}\n{done.stderr}"
        printed = " ".join((done.stdout + done.stderr).split())
        for line in body:
            assert _expected(line) in printed, f"$ {what}: shows {line!r}, printed:\n{done.stdout}{done.stderr}"
