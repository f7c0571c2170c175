"""The command line starts without the interpreter's heavy dependencies (see benchmarks/bench_cli_startup.py).

Each test runs a fresh interpreter, since this process has long imported everything.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
HEAVY = ("scipy", "torch", "pybullet", "py_trees", "cv2", "sklearn", "matplotlib")

PROBE = """
import contextlib, io, json, sys
import skilldsl.cli
with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
    try:
        code = skilldsl.cli.main(sys.argv[1:])
    except SystemExit as exit:  # --help and --version exit through argparse
        code = exit.code
heavy = sorted({name.split(".")[0] for name in sys.modules} & set(json.loads(sys.stdin.read())))
print(json.dumps({"code": code, "heavy": heavy}))
"""


def probe(*argv: str, heavy: tuple[str, ...] = HEAVY) -> dict:
    result = subprocess.run([sys.executable, "-c", PROBE, *argv], input=json.dumps(heavy), cwd=ROOT,
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout)


def test_help_imports_no_heavy_dependency():
    assert probe("--help") == {"code": 0, "heavy": []}


def test_check_of_a_task_with_skills_imports_no_heavy_dependency():
    # pour_drink loads three skill folders and checks their encoders' parameters
    assert probe("check", "tasks/pour_drink.task") == {"code": 0, "heavy": []}


def test_check_of_a_task_with_skills_needs_no_numpy():
    # the encoders' and the BLS's parameters come from their numpy-free tables (encoders/params.py)
    assert probe("check", "tasks/pour_drink.task", heavy=("numpy",)) == {"code": 0, "heavy": []}


def test_check_of_an_invalid_task_imports_no_heavy_dependency(tmp_path):
    bad = tmp_path / "bad.task"
    bad.write_text("task bad\ntree { sequence { wait 1 s\n")
    assert probe("check", str(bad)) == {"code": 2, "heavy": []}


def test_the_library_entry_points_still_import_on_use():
    code = "import skilldsl; print(skilldsl.load_task.__module__, skilldsl.RunResult.__name__)"
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert result.stdout.split() == ["skilldsl.api", "RunResult"], result.stderr
