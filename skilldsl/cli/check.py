"""``skilldsl check FILE...``: validate task files without running them.

Prints ``path: ok`` for each valid file and every diagnostic (with source line and caret) for the others;
exit code 0 when all are valid, 2 otherwise. ``import MODULE`` in a task runs that module's code during the
check; ``--no-import`` (for files from elsewhere) imports only skilldsl's own modules and reports the others.
"""

from __future__ import annotations

import json
import sys

from skilldsl.cli.console import paint, paint_diagnostics
from skilldsl.errors import UserError

EXIT_INVALID = 2
EXAMPLES = """
skilldsl check tasks/pour_drink.task                 # path: ok, or every error as path:line:col
skilldsl check tasks/*.task tasks/*.yaml             # several files; exit 2 if any is invalid
skilldsl check --format json tasks/pour_drink.task   # a JSON list of diagnostics (for editors, CI)
"""


def register(subparsers) -> None:
    parser = subparsers.add_parser("check", help="validate task files (.task, .yaml)",
                                   description="Validate task files: every error as path:line:col.")
    parser.add_argument("files", nargs="+", metavar="FILE", help="task files to check")
    parser.add_argument("--no-import", dest="trusted", action="store_false",
                        help="untrusted files: do not import modules outside skilldsl (`import MODULE` runs code)")
    parser.add_argument("--format", choices=("text", "json"), default="text",
                        help="text (default: path: ok, or each diagnostic with its line) or json (one list "
                             "of diagnostics with path, line, column, end_line, end_column, severity, message)")
    parser.set_defaults(handler=run)


def _load(path: str, trusted: bool) -> None:
    """Load ``path`` as the kind of file it is: a teaching file (``teaching.yaml``, ``*.teaching.yaml``), else a
    task. (The single table of file kinds that `check` knows is issue 27's; teaching files join it there.)"""
    from skilldsl.lang.loader import load_task
    from skilldsl.teaching import is_teaching_file

    if is_teaching_file(path):
        from skilldsl.teaching.file import load_teaching

        load_teaching(path)
    else:
        load_task(path, trusted=trusted)


def check_one(path: str, trusted: bool = True) -> bool:
    """Check one file, printing its outcome; True when it is valid."""
    from skilldsl.lang.errors import TaskError
    from skilldsl.teaching import is_teaching_file

    try:
        _load(path, trusted)
    except TaskError as error:
        print(paint_diagnostics(error.render(), sys.stderr), file=sys.stderr)
        return False
    except UserError as error:
        if not is_teaching_file(path):
            raise
        print(paint_diagnostics(str(error), sys.stderr), file=sys.stderr)
        return False
    except (RecursionError, MemoryError):
        print(f"{path}: error: input too large or too deeply nested", file=sys.stderr)
        return False
    print(f"{path}: {paint('ok', 'green', sys.stdout)}")
    return True


def diagnostics_json(path: str, trusted: bool = True) -> list[dict]:
    """Every diagnostic of one file as a JSON record (see :mod:`skilldsl.cli.diagnostics_json`)."""
    from skilldsl.cli.diagnostics_json import diagnostic_record, user_error_record
    from skilldsl.lang.errors import TaskError

    try:
        _load(path, trusted)
    except TaskError as error:
        return [diagnostic_record(d, path) for d in error.diagnostics]
    except UserError as error:
        from skilldsl.teaching import is_teaching_file

        if not is_teaching_file(path):
            raise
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
