"""`skilldsl eval` with other cell physics: the dev-split judgment of a physics candidate (issue 29).

Runs ``skilldsl eval`` in this process with every robot the campaign builds given the ``RobotConfig`` settings
before ``--`` on top of its own (as ``bench_physics_campaigns.py --against`` does for single episodes), so
that a campaign's rates under the candidate can be compared with the shipped cell's by ``--compare``::

    python benchmarks/eval_against.py objects_sleep=true -- tasks/peg_ring.task --campaign peg_ring \\
        --trials 30 --split dev --workers 1 --out OUT/peg [--compare BASE/peg/peg_ring.json]

The settings reach only robots built in this process, so ``--workers`` must be 1.
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_physics_campaigns import physics_with, settings_of, usage_error  # noqa: E402


def main(argv: list[str]) -> int:
    if "--" not in argv:
        usage_error("expected NAME=VALUE ... -- EVAL ARGUMENTS")
    split = argv.index("--")
    pairs, eval_args = argv[:split], argv[split + 1:]
    workers = [eval_args[i + 1] for i, arg in enumerate(eval_args[:-1]) if arg == "--workers"]
    if workers != ["1"]:
        usage_error("pass --workers 1 (other processes would build the shipped cell)")
    from skilldsl.cli import main as skilldsl

    with physics_with(settings_of(pairs)):
        return skilldsl(["eval", *eval_args])


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
