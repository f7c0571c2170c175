"""``skilldsl demos COMMAND``: make, bring in, check and show a skill's demonstrations.

``generate SKILL`` has the virtual teacher demonstrate a skill from its teaching file (docs/teaching.md) in the
simulated cell, recorded at 50 Hz into ``SKILL/demos/demo_NN.csv`` (or ``--out``), replacing the
``demo_NN.csv`` files already there. Deterministic for a given ``--seed``. Progress goes to stderr on a terminal.
The other commands live beside this module: ``record`` (:mod:`skilldsl.cli.demos_record`), ``import`` and
``export`` (:mod:`skilldsl.cli.demos_data`), ``check`` and ``plot`` (:mod:`skilldsl.cli.demos_check`).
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
#: demonstrations when neither --count nor the teaching file says
DEFAULT_COUNT = 5
EXAMPLES = """
skilldsl demos generate pick                         # the study's 9 demonstrations into skills/pick/demos
skilldsl demos generate skills/stack                 # from skills/stack/teaching.yaml
skilldsl demos generate pour --count 3 --seed 1 --out /tmp/pour_demos
skilldsl demos record stack --scene tasks/scenes/stack.yaml          # teach by hand in the PyBullet window
skilldsl demos import lerobot data/my_dataset --into skills/stack --mapping mapping.yaml
skilldsl demos export skills/pick --to lerobot /tmp/pick_lerobot
skilldsl demos check skills/pick
skilldsl demos plot skills/pick -o pick_demos.png
"""


def register(subparsers) -> None:
    from skilldsl.cli import demos_check, demos_data, demos_record

    parser = subparsers.add_parser("demos", help="make, import, export, check and plot demonstrations",
                                   description="A skill's demonstrations: taught by the simulated teacher from a "
                                               "teaching file, by hand in the PyBullet window, or brought in from "
                                               "LeRobot, robomimic and ROS 2 bags; checked and plotted.")
    commands = parser.add_subparsers(dest="demos_command", metavar="COMMAND", required=True)
    generate = commands.add_parser("generate", help="demonstrate a skill from its teaching file and record it",
                                   description="Demonstrate SKILL COUNT times from its teaching file (a skill "
                                               "folder, a teaching file, or a shipped skill's name) and write the "
                                               "recordings as CSV files.")
    generate.add_argument("skill", metavar="SKILL", help="skill folder, teaching file, or a skill name (skills/NAME, "
                                                         "else the shipped pick, place, pour or place_release)")
    generate.add_argument("--count", type=count_argument, default=None, metavar="N",
                          help="number of demonstrations (default: the teaching file's count)")
    generate.add_argument("--seed", type=int, default=0, help="seed of the teacher and the scenes (default 0)")
    generate.add_argument("--out", metavar="DIR", help="output folder (default: the skill folder's demos/)")
    generate.add_argument("--particles", type=int, default=None, metavar="N",
                          help="particles in the container (default: the cell's)")
    generate.add_argument("--arm", metavar="NAME|FILE",
                          help="the simulated arm: a shipped robot (xarm6, the default) "
                             "or a robot file (docs/robots.md)")
    generate.add_argument("--quiet", action="store_true", help="no progress bar")
    generate.add_argument("--json", action="store_true",
                          help="print one JSON list: path, duration, samples, scene and attempts per recording")
    generate.set_defaults(handler=run)
    demos_record.register(commands)
    demos_data.register(commands)
    demos_check.register(commands)


def count_argument(text: str) -> int:
    import argparse

    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, not {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected at least 1, not {value}")
    return value


def teaching_location(skill: str) -> tuple[Path, Path]:
    """(teaching file, skill folder) of what ``demos generate`` was given (see its help)."""
    from skilldsl.shipped import SKILLS
    from skilldsl.teaching import TEACHING_FILE

    given = Path(skill)
    if given.is_file():
        return given, given.parent
    if given.is_dir():
        if not (given / TEACHING_FILE).is_file():
            raise UserError(f"no {TEACHING_FILE} in the skill folder (docs/teaching.md)", str(given))
        return given / TEACHING_FILE, given
    for root, folder in ((Path("skills"), Path("skills") / skill), (Path(SKILLS), Path("skills") / skill)):
        if (root / skill / TEACHING_FILE).is_file():
            return root / skill / TEACHING_FILE, folder
    if (Path(SKILLS) / skill).is_dir():
        raise UserError(f"skill {skill!r} has no teaching file: its demonstrations are made otherwise (docs/"
                        "teaching.md, 'Skills without a teaching file')")
    raise UserError(f"no teaching file for skill {skill!r}: not a skill folder or teaching file, and neither "
                    f"skills/{skill}/{TEACHING_FILE} nor a shipped skill of that name exists")


def run(args) -> int:
    from tqdm import tqdm

    from skilldsl.demos import save_demo
    from skilldsl.teaching.demonstrator import DemonstrationFailed, demonstrate
    from skilldsl.teaching.file import load_teaching

    path, folder = teaching_location(args.skill)
    teaching = load_teaching(path)
    count = args.count or teaching.count or DEFAULT_COUNT
    arm = None
    if args.arm:
        from skilldsl.sim.description import load_robot

        arm = load_robot(args.arm)      # checked before the first demonstration
    out = Path(args.out) if args.out else folder / "demos"
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise UserError(f"cannot create the output folder: {error}", str(out)) from None
    demos = []
    bar = tqdm(range(count), desc=f"demonstrating {teaching.skill}", unit="demo", file=sys.stderr,
               disable=args.quiet or not sys.stderr.isatty())
    for index in bar:
        try:
            demos.append(demonstrate(teaching, args.seed, index, particles=args.particles, arm=arm))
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
