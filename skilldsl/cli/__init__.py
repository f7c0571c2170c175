"""The ``skilldsl`` command. The only part of skilldsl that knows about argv, exit codes and terminals.

Each subcommand lives in its own module of this package and exposes ``register(subparsers)``, which adds
its parser and sets ``handler`` (a function of the parsed arguments returning an exit code).
Exit codes: 0 success, 1 the task ran and failed, 2 invalid input, 130 interrupted (Ctrl-C), 143 terminated
(SIGTERM, handled like Ctrl-C: a running task halts, stopping the robot, and completes its trace).
"""

from __future__ import annotations

import argparse
import importlib
import signal
import sys
import threading

from skilldsl.cli import console, options
from skilldsl.errors import Terminated, UserError

EXIT_OK, EXIT_FAILED, EXIT_INVALID, EXIT_INTERRUPTED = 0, 1, 2, 130
EXIT_TERMINATED = 128 + signal.SIGTERM
SUBCOMMAND_MODULES = ("check", "show", "fmt", "train", "reproduce", "run", "demos", "eval", "view", "init",
                      "completion", "lsp", "calibrate", "perceive", "xarm_standin")


class _Parser(argparse.ArgumentParser):
    """argparse with exit code 2 and our message format for argument errors."""

    def error(self, message: str):  # noqa: D401 - argparse API
        self.print_usage(sys.stderr)
        raise UserError(message)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="skilldsl", description="Compose robot skills learned from demonstration into tasks.")
    options.add_global_options(parser)
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    subparsers.required = True
    for name in SUBCOMMAND_MODULES:
        module = importlib.import_module(f"skilldsl.cli.{name}")
        module.register(subparsers)
        options.finish_subcommand(subparsers.choices[name.replace("_", "-")], module)
    return parser


def _terminate(signum, frame):
    raise Terminated()


def main(argv: list[str] | None = None) -> int:
    in_main_thread = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGTERM, _terminate) if in_main_thread else None
    try:
        args = build_parser().parse_args(argv)
        console.configure_logging(options.verbosity(args))
        return int(args.handler(args) or 0)
    except UserError as error:
        _print_error(error)
        return EXIT_INVALID
    except KeyboardInterrupt as interruption:
        terminated = isinstance(interruption, Terminated)
        print(f"skilldsl: {'terminated (SIGTERM)' if terminated else 'interrupted'}", file=sys.stderr)
        return EXIT_TERMINATED if terminated else EXIT_INTERRUPTED
    except BrokenPipeError:
        # The reader went away (`skilldsl ... | head`): not an error of ours; silence the final flush.
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_OK
    except OSError as error:  # a path the OS refuses (name too long, permissions) that no loader caught
        where = f"{error.filename}: " if error.filename else ""
        print(f"{where}error: {error.strerror or error}", file=sys.stderr)
        return EXIT_INVALID
    finally:
        if in_main_thread:
            signal.signal(signal.SIGTERM, previous if previous is not None else signal.SIG_DFL)


def _print_error(error: UserError) -> None:
    render = getattr(error, "render", None)
    print(console.paint_diagnostics(render() if callable(render) else str(error), sys.stderr), file=sys.stderr)


if __name__ == "__main__":
    sys.exit(main())
