"""Options every subcommand shares (``--version``, ``-v``, ``-q``) and the examples shown by ``--help``.

A subcommand module may define ``EXAMPLES``, lines of shell commands with a comment each; they are
appended to its ``--help`` as an epilog, laid out as written.
"""

from __future__ import annotations

import argparse

from skilldsl import __version__

EXAMPLES = """\
examples:
  skilldsl init demo && cd demo                 # a project: skills with demonstrations, tasks
  skilldsl check tasks/pour_drink.task          # validate a task file
  skilldsl show tasks/pour_drink.task           # draw its behaviour tree
  skilldsl run tasks/pour_drink.task            # the simulated xArm6 cell (trains missing models)
  skilldsl train skills/pick --encoder gmr      # fit a motion encoder on the demonstrations
  skilldsl completion bash > ~/.local/share/bash-completion/completions/skilldsl

exit codes: 0 success, 1 the task ran and failed, 2 invalid input, 130 interrupted"""


def add_global_options(parser: argparse.ArgumentParser) -> None:
    """``--version`` and ``-v``/``-q`` on the top-level parser, with the examples as its epilog."""
    parser.add_argument("--version", action="version", version=f"skilldsl {__version__}")
    _add_verbosity(parser, default=0)
    parser.epilog = EXAMPLES
    parser.formatter_class = argparse.RawDescriptionHelpFormatter


def finish_subcommand(parser: argparse.ArgumentParser, module) -> None:
    """Give a subcommand's parser ``-v``/``-q`` (also accepted after the subcommand) and its examples."""
    _add_verbosity(parser, default=argparse.SUPPRESS)  # SUPPRESS: keep the top-level value when absent
    examples = getattr(module, "EXAMPLES", None)
    if examples:
        parser.epilog = "examples:\n" + "\n".join(f"  {line}" for line in examples.strip().splitlines())
        parser.formatter_class = argparse.RawDescriptionHelpFormatter


def verbosity(args: argparse.Namespace) -> int:
    """``-v`` count minus ``-q`` count."""
    return getattr(args, "log_verbose", 0) - getattr(args, "log_quiet", 0)


def _add_verbosity(parser: argparse.ArgumentParser, default) -> None:
    group = parser.add_argument_group("output")
    group.add_argument("-v", "--verbose", dest="log_verbose", action="count", default=default,
                       help="say more about what is done (debug detail)")
    group.add_argument("-q", "--quiet", dest="log_quiet", action="count", default=default,
                       help="say less: -q only warnings and errors, -qq only errors")
