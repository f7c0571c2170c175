"""The options of ``skilldsl run`` that watch and steer a run (``--live``, ``--break``, ``--force``) and what
they build: a :class:`~skilldsl.runtime.control.RunController`, and for ``--live`` the page's server
(:mod:`skilldsl.live`). Not a subcommand: ``run`` registers these options and opens a :func:`session`."""

from __future__ import annotations

import argparse
import contextlib
import sys
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import Any

from skilldsl.errors import UserError


def add_arguments(parser: argparse.ArgumentParser) -> None:
    group = parser.add_argument_group("watching and steering the run (docs/live.md)")
    group.add_argument("--live", nargs="?", const=0, type=port, metavar="PORT",
                       help="serve the run's page live on 127.0.0.1 (PORT, default a free one) at the URL printed, "
                            "with a token: the tree lit as it ticks, cameras, blackboard, plots; pause, step, "
                            "breakpoints and forced results from the page (needs skilldsl[live])")
    group.add_argument("--live-wait", action="store_true",
                       help="with --live: hold the first tick until a viewer has connected")
    group.add_argument("--break", dest="breakpoints", action="append", default=[], metavar="NODE_PATH[:after]",
                       help="stop before the node starts (:after: after it ends), the node named by its trace path "
                            "(repeatable); without --live, type a command at the prompt to go on")
    group.add_argument("--break-all-marked", action="store_true",
                       help="also stop at the nodes the task marks with @break (a live run always does)")
    group.add_argument("--force", dest="forces", action="append", default=[],
                       metavar="NODE_PATH=FAILURE|SUCCESS[:once]",
                       help="the node returns this status instead of running, every time (:once: the next time "
                            "only); marked in the trace as a forced event (repeatable)")


def port(text: str) -> int:
    """A ``--live`` port (0: a free one); argparse's type."""
    try:
        port = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a port number, not {text!r} (write FILE before --live)") from None
    if not 0 <= port <= 65535:
        raise argparse.ArgumentTypeError(f"expected a port from 0 to 65535, not {port}")
    return port


def wanted(args) -> bool:
    """Whether any of these options was given."""
    return args.live is not None or bool(args.breakpoints or args.forces or args.break_all_marked or args.live_wait)


@dataclass
class Session:
    """What a run is given: its ``controller``, the ``on_event`` hook and the monitors to attach (None each when
    not asked for)."""

    controller: Any = None
    on_event: Callable[[dict], None] | None = None
    attachers: list[Callable] = field(default_factory=list)

    def recorder(self, recorder: Callable | None) -> Callable | None:
        """``recorder(robot) -> monitor`` for :func:`skilldsl.api.run_task`: the given one (``--record``) and the
        live page's feed, both attached, both called after every tick."""
        attachers = [a for a in (recorder, *self.attachers) if a is not None]
        if len(attachers) <= 1:
            return attachers[0] if attachers else None

        def attach(robot):
            monitors = [attacher(robot) for attacher in attachers]

            def monitor(t: float) -> None:
                for each in monitors:
                    each(t)

            return monitor

        return attach


@contextlib.contextmanager
def session(args, root) -> Iterator[Session]:
    """The controller (and with ``--live`` the page's server, closed at the end) of these options, for the
    compiled tree of ``root`` (the paths of ``--break`` and ``--force`` are checked against it first)."""
    if not wanted(args):
        yield Session()
        return
    if args.live_wait and args.live is None:
        raise UserError("--live-wait holds the run until a viewer of the live page connects: give --live too")
    from skilldsl.runtime.control import RunController, parse_breakpoint, parse_force
    from skilldsl.runtime.trace import node_paths

    try:
        breakpoints = [parse_breakpoint(text) for text in args.breakpoints]
        forces = [parse_force(text) for text in args.forces]
    except ValueError as error:
        raise UserError(str(error)) from None
    controller = RunController(breakpoints, forces, marked=args.live is not None or args.break_all_marked)
    controller.check(node_paths(root))
    if args.live is None:
        controller.on_stop = _prompt
        yield Session(controller)
        return
    from skilldsl.live import LiveRun

    live = LiveRun(controller, port=args.live, wait=args.live_wait).start()
    print(f"live page: {live.url}" + (" (waiting for a viewer before the first tick)" if args.live_wait else ""),
          file=sys.stderr, flush=True)
    try:
        yield Session(controller, live.feed.on_event, [live.feed.attach])
    finally:
        live.close()
        print("live page: the run has ended; the open pages keep it as a replay", file=sys.stderr, flush=True)


@contextlib.contextmanager
def campaign_page(args) -> Iterator[Any]:
    """``skilldsl eval --live``: a :class:`skilldsl.live.campaign.CampaignPage` (served from the first campaign
    on, closed at the end), or None without ``--live``."""
    if args.live is None:
        if args.live_wait:
            raise UserError("--live-wait holds the campaign until a viewer of the live page connects: give --live too")
        yield None
        return
    from skilldsl.live.campaign import CampaignPage

    page = CampaignPage(f"skilldsl eval {args.target}", args.live, args.live_wait)
    try:
        yield page
    finally:
        page.close()


#: what the prompt of a run stopped without a live page understands
_PROMPT = {"s": "step", "step": "step", "f": "finish", "finish": "finish", "c": "resume", "continue": "resume",
           "r": "resume", "resume": "resume", "h": "halt", "halt": "halt", "q": "halt"}


def _prompt(controller, stop) -> None:
    """A run stopped without a live page: say where, and read what to do from the terminal (no terminal:
    go on, so that a script with --break does not hang)."""
    where = f"{stop.when} '{stop.node}'" if stop.node else "between ticks"
    print(f"stopped {where} ({stop.reason}) at {stop.t:.2f} s, tick {stop.tick}", file=sys.stderr, flush=True)
    if not sys.stdin.isatty():
        controller.resume()
        return
    while True:
        answer = input("[s]tep, [f]inish the node, [c]ontinue, [h]alt? ").strip().lower() or "c"
        verb = _PROMPT.get(answer)
        if verb is not None:
            getattr(controller, verb)()
            return
