"""``skilldsl check FILE...``: validate task, scene, robot and skill files without running them.

Each file is recognised (:mod:`skilldsl.cli.file_kinds`: a ``.task`` file, ``skill.yaml``, a YAML file's
``$schema`` modeline, else its top-level keys) and checked against its own format. Prints ``path: ok`` for
each valid file (``path: ok (scene file)`` for the other kinds) and every diagnostic, located, for the others;
exit code 0 when all are valid, 2 otherwise. ``import MODULE`` in a task runs that module's code during the
check; ``--no-import`` (for files from elsewhere) imports only skilldsl's own modules and reports the others.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from skilldsl.cli.console import paint, paint_diagnostics
from skilldsl.errors import UserError

EXIT_INVALID = 2
EXAMPLES = """
skilldsl check tasks/pour_drink.task                 # path: ok, or every error as path:line:col
skilldsl check tasks/*.task tasks/*.yaml             # several files; exit 2 if any is invalid
skilldsl check tasks/scenes/*.yaml skills/pick/skill.yaml   # scene, robot and skill files too
skilldsl check --format json tasks/pour_drink.task   # a JSON list of diagnostics (for editors, CI)
"""


def register(subparsers) -> None:
    parser = subparsers.add_parser("check", help="validate task, scene, robot and skill files",
                                   description="Validate task, scene, robot and skill files: every error as "
                                               "path:line:col.")
    parser.add_argument("files", nargs="+", metavar="FILE", help="files to check (each recognised by its kind)")
    parser.add_argument("--no-import", dest="trusted", action="store_false",
                        help="untrusted files: do not import modules outside skilldsl (`import MODULE` runs code)")
    parser.add_argument("--format", choices=("text", "json"), default="text",
                        help="text (default: path: ok, or each diagnostic with its line) or json (one list "
                             "of diagnostics with path, line, column, end_line, end_column, severity, message)")
    parser.set_defaults(handler=run)


def _check(path: str, trusted: bool) -> str:
    """Check one file of any kind; returns the kind's name. Raises what is wrong with it."""
    from skilldsl.cli.file_kinds import kind_of

    kind = kind_of(path)
    kind.check(Path(path), trusted)
    return kind.name


def check_one(path: str, trusted: bool = True) -> bool:
    """Check one file, printing its outcome; True when it is valid."""
    from skilldsl.lang.errors import TaskError

    try:
        kind = _check(path, trusted)
    except TaskError as error:
        print(paint_diagnostics(error.render(), sys.stderr), file=sys.stderr)
        return False
    except UserError as error:
        print(paint_diagnostics(str(error), sys.stderr), file=sys.stderr)
        return False
    except (RecursionError, MemoryError):
        print(f"{path}: error: input too large or too deeply nested", file=sys.stderr)
        return False
    what = "" if kind == "task" else f" ({kind} file)"
    print(f"{path}: {paint('ok', 'green', sys.stdout)}{what}")
    return True


def diagnostics_json(path: str, trusted: bool = True) -> list[dict]:
    """Every diagnostic of one file as a JSON record (see :mod:`skilldsl.cli.diagnostics_json`)."""
    from skilldsl.cli.diagnostics_json import diagnostic_record, user_error_record
    from skilldsl.lang.errors import TaskError

    try:
        _check(path, trusted)
    except TaskError as error:
        return [diagnostic_record(d, path) for d in error.diagnostics]
    except UserError as error:
        return [user_error_record(error, path)]
    except (RecursionError, MemoryError):
        return [user_error_record(UserError("input too large or too deeply nested", path), path)]
    return []


def run(args) -> int:
    if args.format == "json":
        records = [record for path in args.files for record in diagnostics_json(path, args.trusted)]
        print(json.dumps(records, indent=1))
        return EXIT_INVALID if any(r["severity"] == "error" for r in records) else 0
    results = [check_one(path, args.trusted) for path in args.files]
    return 0 if all(results) else EXIT_INVALID
