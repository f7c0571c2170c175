"""Helpers of the reliability tests: run the CLI in-process and capture what a user sees."""

from __future__ import annotations

import contextlib
import shutil
import signal
import tracemalloc
from dataclasses import dataclass
from pathlib import Path

from skilldsl.cli import main

EXAMPLES = Path(__file__).resolve().parents[2] / "tasks" / "examples"
SCENE_YAML = """markers:
  2: {position: [0.45, 0.10, 0.05], rpy_deg: [0, 0, 0]}
  1: {position: [0.35, -0.15, 0.05], rpy_deg: [0, 0, 0], graspable: true}
"""
#: a task that only waits (no skill to train): long enough in robot time to be interrupted
LONG_WAIT_TASK = """task long_wait
tree {
    sequence memory {
        gripper open
        wait(100000 s)
    }
}
"""


@dataclass
class Outcome:
    code: int
    out: str
    err: str


def cli(capsys, *argv) -> Outcome:
    """Run ``skilldsl ARGV`` in this process; the exit code and what it printed."""
    code = main([str(a) for a in argv])
    captured = capsys.readouterr()
    assert "Traceback" not in captured.err
    return Outcome(code, captured.out, captured.err)


def example_copy(tmp_path: Path) -> Path:
    """A copy of tasks/examples (tasks, the reach skill with its trained model) and a scene, in tmp_path."""
    folder = tmp_path / "examples"
    shutil.copytree(EXAMPLES, folder)
    (folder / "scene.yaml").write_text(SCENE_YAML)
    return folder


def command_folder(parent: Path) -> Path:
    """A copy of tasks/examples with a scene and an empty sub/ folder, in ``parent``: where the command-line
    fuzz runs its commands."""
    folder = parent / "examples"
    shutil.copytree(EXAMPLES, folder)
    (folder / "scene.yaml").write_text(SCENE_YAML)
    (folder / "sub").mkdir()
    return folder


def snapshot(folder: Path) -> dict[str, bytes]:
    """Every file under ``folder`` (relative path -> content): compare two to see what a command wrote."""
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*"))
            if p.is_file() and not p.is_symlink()}


class Overtime(BaseException):
    """An example that ran past its time bound (a BaseException: no loader's ``except Exception`` hides it)."""


@contextlib.contextmanager
def bounded(seconds: float, megabytes: float):
    """Fail the block if it runs longer than ``seconds`` (a SIGALRM interrupts it, so a hang ends) or its
    Python and numpy allocations peak above ``megabytes`` (tracemalloc)."""
    def overtime(signum, frame):
        raise Overtime(f"ran over its bound of {seconds:g} s")

    previous = signal.signal(signal.SIGALRM, overtime)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    tracemalloc.start()
    try:
        yield
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
        tracemalloc.stop()
    assert peak <= megabytes * 2**20, f"peaked at {peak / 2**20:.0f} MB, over its bound of {megabytes:g} MB"
