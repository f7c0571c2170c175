"""``skilldsl init DIR``: a new project from the shipped skills and tasks.

Writes ``DIR/skills/<skill>/`` (skill.yaml and demonstrations), ``DIR/tasks/`` (the shipped tasks and
examples) and ``DIR/README.md``. DIR must be new or empty: nothing is overwritten.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

from skilldsl.errors import UserError

EXAMPLES = """
skilldsl init demo && cd demo && skilldsl check tasks/pour_drink.task
skilldsl init . --json                               # into the current (empty) folder; the files as JSON
"""


def register(subparsers) -> None:
    parser = subparsers.add_parser("init", help="write a new project: skills with demonstrations, tasks",
                                   description="Write a project folder with the shipped skill folders "
                                               "(skill.yaml and demonstrations), tasks and a README.")
    parser.add_argument("folder", metavar="DIR", help="folder to create (new or empty)")
    parser.add_argument("--json", action="store_true", help="print the files written as one JSON object")
    parser.set_defaults(handler=run)


def run(args) -> int:
    from skilldsl.shipped import write_project

    folder = Path(args.folder)
    try:
        written = write_project(folder)
    except FileExistsError:
        raise UserError("folder is not empty: skilldsl init writes only into a new or empty folder",
                        str(folder)) from None
    except OSError as error:
        raise UserError(f"cannot write the project: {error.strerror or error}", str(folder)) from None
    files = [os.path.relpath(path, folder) for path in written]
    if args.json:
        print(json.dumps({"folder": str(folder), "files": files}, indent=1))
        return 0
    skills = sorted({Path(f).parts[1] for f in files if f.startswith("skills" + os.sep)})
    print(f"wrote {len(files)} files into {folder}: skills {', '.join(skills)}; tasks; README.md")
    print(f"next: cd {folder} && skilldsl check tasks/pour_drink.task && skilldsl run tasks/pour_drink.task")
    return 0
