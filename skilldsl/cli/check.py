"""``skilldsl check FILE...``: validate task files without running them.

Prints ``path: ok`` for each valid file and every diagnostic (with source line and caret) for the others;
exit code 0 when all are valid, 2 otherwise. ``import MODULE`` in a task runs that module's code during the
check; ``--no-import`` (for files from elsewhere) imports only skilldsl's own modules and reports the others.
"""

from __future__ import annotations

import sys

from skilldsl.lang.errors import TaskError
from skilldsl.lang.loader import load_task

EXIT_INVALID = 2


def register(subparsers) -> None:
    parser = subparsers.add_parser("check", help="validate task files (.task, .yaml)",
                                   description="Validate task files: every error as path:line:col.")
    parser.add_argument("files", nargs="+", metavar="FILE", help="task files to check")
    parser.add_argument("--no-import", dest="trusted", action="store_false",
                        help="untrusted files: do not import modules outside skilldsl (`import MODULE` runs code)")
    parser.set_defaults(handler=run)


def check_one(path: str, trusted: bool = True) -> bool:
    """Check one file, printing its outcome; True when it is valid."""
    try:
        load_task(path, trusted=trusted)
    except TaskError as error:
        print(error.render(), file=sys.stderr)
        return False
    except (RecursionError, MemoryError):
        print(f"{path}: error: input too large or too deeply nested", file=sys.stderr)
        return False
    print(f"{path}: ok")
    return True


def run(args) -> int:
    results = [check_one(path, args.trusted) for path in args.files]
    return 0 if all(results) else EXIT_INVALID
