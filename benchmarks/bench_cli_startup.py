"""Start-up time of the command line against the imports it cannot avoid (goal: within 1.5x).

    python benchmarks/bench_cli_startup.py [--runs 9] [--task tasks/pour_drink.task]

The reference is ``python -c "import numpy, yaml, lark"``: every skilldsl command reads YAML, parses with
lark and builds numpy arrays. Each command is a fresh process, the commands run interleaved (reference,
then each command, then again) so that a busy machine slows them alike; the figures are medians of
``--runs`` rounds and each ratio is median(command) / median(reference).

skilldsl's bytecode is compiled first (``compileall``, as pip does when it installs a wheel): the reference's
packages have theirs, and an editable install under ``PYTHONDONTWRITEBYTECODE=1`` would otherwise compile
every skilldsl module from source on every start.
"""

from __future__ import annotations

import argparse
import compileall
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def skilldsl_command() -> list[str]:
    """The installed ``skilldsl`` script next to this interpreter, else ``python -m skilldsl.cli``."""
    script = Path(sys.executable).with_name("skilldsl")
    if script.is_file():
        return [str(script)]
    found = shutil.which("skilldsl")
    return [found] if found else [sys.executable, "-m", "skilldsl.cli"]


def wall_seconds(argv: list[str]) -> float:
    start = time.perf_counter()
    completed = subprocess.run(argv, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    elapsed = time.perf_counter() - start
    if completed.returncode != 0:
        raise SystemExit(f"{' '.join(argv)} exited with {completed.returncode}: {completed.stderr.decode()}")
    return elapsed


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=9, help="rounds of every command (default 9)")
    parser.add_argument("--task", default="tasks/pour_drink.task", help="task file for `skilldsl check`")
    args = parser.parse_args()
    cli = skilldsl_command()
    compileall.compile_dir(ROOT / "skilldsl", quiet=1)
    commands = {
        "import numpy, yaml, lark": [sys.executable, "-c", "import numpy, yaml, lark"],
        "skilldsl --version": [*cli, "--version"],
        "skilldsl --help": [*cli, "--help"],
        f"skilldsl check {args.task}": [*cli, "check", args.task],
    }
    for argv in commands.values():  # warm the file cache and the bytecode
        wall_seconds(argv)
    samples: dict[str, list[float]] = {name: [] for name in commands}
    for _ in range(args.runs):
        for name, argv in commands.items():
            samples[name].append(wall_seconds(argv))
    medians = {name: statistics.median(values) for name, values in samples.items()}
    reference = medians["import numpy, yaml, lark"]
    print(f"{'command':<40} {'median [s]':>10} {'min [s]':>8} {'ratio':>6}   ({args.runs} runs each)")
    for name, median in medians.items():
        print(f"{name:<40} {median:10.3f} {min(samples[name]):8.3f} {median / reference:6.2f}")


if __name__ == "__main__":
    main()
