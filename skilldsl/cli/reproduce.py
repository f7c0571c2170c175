"""``skilldsl reproduce SKILL_DIR [--encoder NAME|all] [--align phase|time] [--json] [--plot PATH]``.

Every demonstration is reproduced from its own start and goal with each encoder (trained on first use and
cached in the skill folder); the table gives RMSE of position [m] and orientation [deg], Hausdorff
distance [m] and integrated squared jerk [m^2/s^5], each the mean over the demonstrations, like Tables
II-IV of the comparative study. The RMSEs pair the samples by phase (default) or, with ``--align time``,
by time since the start (for encoders whose output runs on past the duration while converging, e.g. DMP).
``--json`` prints the same numbers (and the per-demonstration ones) as JSON;
``--plot`` writes a PNG of the demonstrations against the reproductions.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from skilldsl.cli.train import selected_encoders

DESCRIPTION = ("Reproduce every demonstration of a skill from its "
               "own start and goal and print the reproduction metrics.")
EXAMPLES = """
skilldsl reproduce skills/pick                       # the table for the skill's encoder
skilldsl reproduce skills/pick --encoder all --plot pick.png
skilldsl reproduce skills/pour --encoder dmp --align time --json
"""


def register(subparsers) -> None:
    parser = subparsers.add_parser("reproduce", help="reproduce a skill's demonstrations and print the metrics",
                                   description=DESCRIPTION)
    parser.add_argument("skill_dir", metavar="SKILL_DIR", help="skill folder (with skill.yaml and demos/)")
    parser.add_argument("--encoder", default=None, metavar="NAME|all",
                        help="encoder (default: the skill's encoder; 'all' for every encoder)")
    parser.add_argument("--align", choices=("phase", "time"), default="phase",
                        help="pair demonstrated and generated samples by phase (default) or by time")
    parser.add_argument("--json", action="store_true", help="print the metrics as JSON")
    parser.add_argument("--plot", type=Path, default=None, metavar="PATH",
                        help="write a PNG of demonstrations vs reproductions")
    parser.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    from skilldsl.evaluation.skill_reproduction import format_table, plot_reproductions, reproduce
    from skilldsl.files.outputs import check_output
    from skilldsl.skills.folder import Skill

    skill = Skill.load(args.skill_dir)
    if args.plot is not None:
        check_output(args.plot, inputs=skill.input_files())
    report = reproduce(skill, selected_encoders(args.encoder, skill), align=args.align)
    if args.json:
        print(json.dumps(report.as_dict(), indent=2))
    else:
        print(format_table(report))
    if args.plot is not None:
        plot_reproductions(report, args.plot)
        print(f"plot written to {args.plot}", file=sys.stderr if args.json else sys.stdout)
    return 0
