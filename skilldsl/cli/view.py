"""``skilldsl view DIR|TRACE``: write the HTML replay of a recorded run (or of a bare trace) and say where.

The page is one self-contained file (no network, every asset inline): the tree coloured by status at the
slider's time, the blackboard, the events, plots of the TCP and the wrench and, for recordings of the
simulated cell, the overview video and the wrist images. Default output: DIR/replay.html, or TRACE's
name with ``.html``.
"""

from __future__ import annotations

from pathlib import Path

from skilldsl.errors import UserError

EXAMPLES = """
skilldsl view run/                                   # run/replay.html from `skilldsl run TASK --record run/`
skilldsl view run.jsonl -o run.html                  # a kinematic or bare-trace run (no video)
"""

def register(subparsers) -> None:
    parser = subparsers.add_parser("view", help="write the HTML replay of a recorded run",
                                   description="Write one self-contained HTML page that replays a run recorded "
                                               "with `skilldsl run --record DIR` (or a bare --trace file).")
    parser.add_argument("source", metavar="DIR|TRACE", help="a recording folder or a JSON-lines trace")
    parser.add_argument("-o", "--output", metavar="OUT.html", help="where to write the page")
    parser.set_defaults(handler=run)


def default_output(source: Path) -> Path:
    from skilldsl.replay.recording import PAGE

    return source / PAGE if source.is_dir() else source.with_suffix(".html")


def run(args) -> int:
    from skilldsl.files.outputs import check_output
    from skilldsl.replay import write_page

    source = Path(args.source)
    output = Path(args.output) if args.output else default_output(source)
    check_output(output, inputs=_inputs(source))
    try:
        written = write_page(source, output)
    except OSError as error:
        raise UserError(f"cannot write the page: {error.strerror or error}", str(output)) from None
    print(f"wrote {written}")
    return 0


def _inputs(source: Path) -> list[Path]:
    """The files the page is made of: the trace, or every file of the recording folder but an earlier page."""
    from skilldsl.files.inputs import is_dir
    from skilldsl.replay.recording import PAGE

    if not is_dir(source):
        return [source]
    return [source, *(path for path in source.rglob("*") if path != source / PAGE)]
