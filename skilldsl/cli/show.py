"""``skilldsl show FILE``: draw the compiled behaviour tree (py_trees.display).

Formats: ``ascii`` and ``unicode`` text trees, ``dot`` (Graphviz source) and ``png`` (rendered by
Graphviz's ``dot`` program, which must be installed). Text goes to stdout unless ``-o`` is given.
"""

from __future__ import annotations

import shutil
import sys
from typing import TYPE_CHECKING

from skilldsl.cli.console import print_warnings
from skilldsl.errors import UserError
from skilldsl.files.outputs import check_output, write_atomic

if TYPE_CHECKING:
    import py_trees

FORMATS = ("ascii", "unicode", "dot", "png")
EXAMPLES = """
skilldsl show tasks/pour_drink.task                  # the tree as unicode text
skilldsl show tasks/pour_drink.task --format png -o tree.png   # rendered by Graphviz
"""


def register(subparsers) -> None:
    parser = subparsers.add_parser("show", help="draw a task's behaviour tree",
                                   description="Draw the behaviour tree a task compiles to.")
    parser.add_argument("file", metavar="FILE", help="task file (.task or .yaml)")
    parser.add_argument("--format", choices=FORMATS, default="unicode", help="output format (default unicode)")
    parser.add_argument("-o", "--output", metavar="OUT", help="write here (required for png)")
    parser.add_argument("--status", metavar="TRACE",
                        help="print the tree with each node's final status and message in this run's trace "
                             "(a JSON-lines trace or a recording folder)")
    parser.set_defaults(handler=run)


def render(root: py_trees.behaviour.Behaviour, fmt: str) -> str | bytes:
    """The tree in format ``fmt``: text for ascii/unicode/dot, PNG bytes for png."""
    import py_trees

    from skilldsl.compiler.display import text_tree

    if fmt in ("ascii", "unicode"):
        return text_tree(root, fmt)
    graph = py_trees.display.dot_tree(root)
    if fmt == "dot":
        return graph.to_string()
    if shutil.which("dot") is None:
        raise UserError("--format png needs Graphviz's `dot` program; install graphviz "
                        "(e.g. apt-get install graphviz) or use --format dot")
    return graph.create(format="png")


def run(args) -> int:
    from skilldsl.compiler.stand_ins import with_stand_ins
    from skilldsl.compiler.tree import compile_task
    from skilldsl.lang.errors import Reporter
    from skilldsl.lang.loader import ImportPolicy, load_task, source_files

    # show draws a tree without running any task file's code: a module that is not an installed plugin is not
    # imported, and its actions are drawn as stand-ins
    imports = ImportPolicy(trusted=False, severity="warning", why="show runs no task file's code",
                           hint="its actions are drawn as stand-ins; `skilldsl check` imports it")
    if args.format == "png" and not args.output:
        raise UserError("--format png needs -o OUT.png")
    reporter = Reporter()
    task = load_task(args.file, trusted=imports, reporter=reporter)
    print_warnings(reporter)
    if args.output:
        check_output(args.output, inputs=[*source_files(task), *([args.status] if args.status else [])])
    root = compile_task(task, actions=with_stand_ins(task)).root
    output = _with_status(root, args.status) if args.status else render(root, args.format)
    if args.output:
        write_atomic(args.output, output if isinstance(output, bytes) or output.endswith("\n") else output + "\n")
    else:
        sys.stdout.write(output if output.endswith("\n") else output + "\n")
    return 0


def _with_status(root, source: str) -> str:
    from skilldsl.replay.page import load_source
    from skilldsl.replay.status_tree import status_tree

    trace, _ = load_source(source)
    return status_tree(root, trace)
