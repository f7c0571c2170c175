"""``skilldsl demos generate SKILL``: the virtual teacher demonstrates a skill in the simulated cell.

Writes ``--count`` demonstrations (default: as many as the comparative study collected: 9 PICK, 5 PLACE,
6 POUR) recorded at 50 Hz into ``skills/<skill>/demos/demo_NN.csv`` (or ``--out``), replacing the CSV
files already there. Deterministic for a given ``--seed``. Progress goes to stderr on a terminal.
"""

from __future__ import annotations

import json
import logging
import re
import sys
from pathlib import Path

from skilldsl.errors import UserError

log = logging.getLogger(__name__)
EXIT_OK = 0
#: the files this command writes (and replaces on the next run)
DEMO_NAME = re.compile(r"demo_\d+\.csv")
EXAMPLES = """
skilldsl demos generate pick                         # the study's 9 demonstrations into skills/pick/demos
skilldsl demos generate pour --count 3 --seed 1 --out /tmp/pour_demos
"""


def register(subparsers) -> None:
    parser = subparsers.add_parser("demos", help="generate demonstrations with the simulated teacher",
                                   description="Demonstrations of the skills by a simulated teacher in the "
                                               "PyBullet cell, recorded at 50 Hz as CSV files.")
    commands = parser.add_subparsers(dest="demos_command", metavar="COMMAND", required=True)
    generate = commands.add_parser("generate", help="demonstrate a skill and record it",
                                   description="Demonstrate SKILL (pick, place, pour or place_release) COUNT times "
                                               "in random scenes and write the recordings as CSV files.")
    generate.add_argument("skill", metavar="SKILL", help="pick, place, pour or place_release")
    generate.add_argument("--count", type=_count, default=None, metavar="N",
                          help="number of demonstrations (default: the study's 9 pick, 5 place, 6 pour)")
    generate.add_argument("--seed", type=int, default=0, help="seed of the teacher and the scenes (default 0)")
    generate.add_argument("--out", metavar="DIR", help="output folder (default: skills/SKILL/demos)")
    generate.add_argument("--particles", type=int, default=None, metavar="N",
                          help="particles in the container (default: the cell's)")
    generate.add_argument("--arm", metavar="NAME|FILE",
                          help="the simulated arm: a shipped robot (xarm6, the default) "
                             "or a robot file (docs/robots.md)")
    generate.add_argument("--quiet", action="store_true", help="no progress bar")
    generate.add_argument("--json", action="store_true",
                          help="print one JSON list: path, duration, samples, scene and attempts per recording")
    generate.set_defaults(handler=run)


def _count(text: str) -> int:
    import argparse

    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, not {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected at least 1, not {value}")
    return value


def run(args) -> int:
    from tqdm import tqdm

    from skilldsl.demos import save_demo
    from skilldsl.teaching.scenarios import SKILLS, STUDY_COUNTS, DemonstrationFailed, demonstrate

    if args.skill not in SKILLS:
        raise UserError(f"no teaching scenario for skill {args.skill!r} (known: {', '.join(SKILLS)})")
    count = args.count or STUDY_COUNTS[args.skill]
    arm = None
    if args.arm:
        from skilldsl.sim.description import load_robot

        arm = load_robot(args.arm)      # checked before the first demonstration
    out = Path(args.out) if args.out else Path("skills") / args.skill / "demos"
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise UserError(f"cannot create the output folder: {error}", str(out)) from None
    demos = []
    bar = tqdm(range(count), desc=f"demonstrating {args.skill}", unit="demo", file=sys.stderr,
               disable=args.quiet or not sys.stderr.isatty())
    for index in bar:
        try:
            demos.append(demonstrate(args.skill, args.seed, index, particles=args.particles, arm=arm))
        except DemonstrationFailed as error:
            raise UserError(str(error)) from None
    _remove_earlier_demos(out)
    records = []
    for index, demo in enumerate(demos):
        path = out / f"demo_{index + 1:02d}.csv"
        save_demo(demo.trajectory, path)
        records.append({"path": str(path), "duration": demo.trajectory.duration, "samples": len(demo.trajectory.t),
                        "scene": demo.scene, "attempts": demo.attempts})
        if args.json:
            continue
        print(f"{path}: {demo.trajectory.duration:5.2f} s, {len(demo.trajectory.t)} samples, scene {demo.scene}"
              f"{'' if demo.attempts == 1 else f' ({demo.attempts} attempts)'}")
    if args.json:
        print(json.dumps(records, indent=1, default=str))
    return EXIT_OK


def _remove_earlier_demos(out: Path) -> None:
    """Remove the demonstrations an earlier run wrote (``demo_NN.csv``), so that the folder holds the new set;
    other CSV files are the user's: kept, with a warning that training reads them too."""
    for path in sorted(out.glob("*.csv")):
        if DEMO_NAME.fullmatch(path.name):
            path.unlink()
        else:
            log.warning("%s is not a demonstration this command writes: kept, and training will read it too", path)
