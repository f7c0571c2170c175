"""``skilldsl fmt FILE [--to yaml|task] [-o OUT]``: print a task file in either syntax.

Converting there and back gives the same AST, and keeps the comments (each above the declaration or node it
was written above). Without ``--to`` the file is re-printed in its own syntax.
"""

from __future__ import annotations

EXAMPLES = """
skilldsl fmt tasks/pour_drink.task                   # re-print in the grammar syntax
skilldsl fmt tasks/pour_drink.task --to yaml -o pour_drink.yaml   # convert to YAML
"""


def register(subparsers) -> None:
    parser = subparsers.add_parser("fmt", help="format or convert a task file (.task <-> .yaml)",
                                   description="Print a task file in the grammar (task) or YAML syntax.")
    parser.add_argument("file", metavar="FILE", help="task file (.task, .yaml or .yml)")
    parser.add_argument("--to", choices=("yaml", "task"), default=None,
                        help="output syntax (default: the syntax of FILE)")
    parser.add_argument("-o", "--output", metavar="OUT", default=None, help="write here instead of stdout")
    parser.set_defaults(handler=run)


def run(args) -> int:
    from pathlib import Path

    from skilldsl.files.outputs import check_output, write_atomic
    from skilldsl.lang.comments import attach
    from skilldsl.lang.errors import Reporter
    from skilldsl.lang.format import to_task, to_yaml
    from skilldsl.lang.loader import parse_file, syntax_of

    if args.output is not None:
        check_output(args.output, inputs=[args.file])
    reporter = Reporter()
    task = parse_file(args.file, reporter)   # reads the file once (bounded), imports nothing
    target = args.to or syntax_of(args.file) or "task"
    comments = attach(task, reporter.sources[str(Path(args.file))], syntax_of(args.file) or "task")
    text = to_yaml(task, comments) if target == "yaml" else to_task(task, comments)
    if args.output is None:
        print(text, end="")
        return 0
    write_atomic(args.output, text)
    return 0
