"""``skilldsl show FILE``: draw the compiled behaviour tree (py_trees.display).

Formats: ``ascii`` and ``unicode`` text trees, ``dot`` (Graphviz source) and ``png`` (rendered by
Graphviz's ``dot`` program, which must be installed). Text goes to stdout unless ``-o`` is given.
"""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

import py_trees

from skilldsl import api
from skilldsl.display import text_tree
from skilldsl.errors import UserError

FORMATS = ("ascii", "unicode", "dot", "png")


def register(subparsers) -> None:
    parser = subparsers.add_parser("show", help="draw a task's behaviour tree",
                                   description="Draw the behaviour tree a task compiles to.")
    parser.add_argument("file", metavar="FILE", help="task file (.task or .yaml)")
    parser.add_argument("--format", choices=FORMATS, default="unicode", help="output format (default unicode)")
    parser.add_argument("-o", "--output", metavar="OUT", help="write here (required for png)")
    parser.set_defaults(handler=run)


def render(root: py_trees.behaviour.Behaviour, fmt: str) -> str | bytes:
    """The tree in format ``fmt``: text for ascii/unicode/dot, PNG bytes for png."""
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
    if args.format == "png" and not args.output:
        raise UserError("--format png needs -o OUT.png")
    task = api.load_task(args.file)
    output = render(api.compile(task).root, args.format)
    if args.output:
        path = Path(args.output)
        try:
            if isinstance(output, bytes):
                path.write_bytes(output)
            else:
                path.write_text(output if output.endswith("\n") else output + "\n", encoding="utf-8")
        except OSError as error:
            raise UserError(f"cannot write {path}: {error.strerror or error}") from None
    else:
        sys.stdout.write(output if output.endswith("\n") else output + "\n")
    return 0
