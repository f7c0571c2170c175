"""The ``skilldsl`` command. The only part of skilldsl that knows about argv, exit codes and terminals.

Each subcommand lives in its own module of this package and exposes ``register(subparsers)``, which adds
its parser and sets ``handler`` (a function of the parsed arguments returning an exit code).
Exit codes: 0 success, 1 the task ran and failed, 2 invalid input, 130 interrupted.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from skilldsl.cli import console, options
from skilldsl.errors import UserError

EXIT_OK, EXIT_FAILED, EXIT_INVALID, EXIT_INTERRUPTED = 0, 1, 2, 130
SUBCOMMAND_MODULES = ("check", "show", "fmt", "train", "reproduce", "run", "demos", "eval")
SUBCOMMAND_MODULES += ("init", "completion", "lsp")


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
        try:
            module = importlib.import_module(f"skilldsl.cli.{name}")
        except ModuleNotFoundError as exc:
            if exc.name != f"skilldsl.cli.{name}":
                raise
            continue
        module.register(subparsers)
        options.finish_subcommand(subparsers.choices[name], module)
    return parser


def main(argv: list[str] | None = None) -> int:
    try:
        args = build_parser().parse_args(argv)
        console.configure_logging(options.verbosity(args))
        return int(args.handler(args) or 0)
    except UserError as error:
        _print_error(error)
        return EXIT_INVALID
    except KeyboardInterrupt:
        print("skilldsl: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:
        # The reader went away (`skilldsl ... | head`): not an error of ours; silence the final flush.
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_OK


def _print_error(error: UserError) -> None:
    render = getattr(error, "render", None)
    print(console.paint_diagnostics(render() if callable(render) else str(error), sys.stderr), file=sys.stderr)


if __name__ == "__main__":
    sys.exit(main())
