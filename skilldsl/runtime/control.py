"""Pausing, stepping and forcing a running tree: the tick loop's debugger (``skilldsl run --break``, ``--force``,
``--live``).

A :class:`RunController` handed to :func:`skilldsl.runtime.loop.run` is consulted before every tick
(:meth:`~RunController.before_tick`), after the trace recorded each ticked node when a stop is due there
(:attr:`~RunController.stop_due`, :meth:`~RunController.serve_stop`) and, for the nodes it watches (those with a
breakpoint, a forced result, or that it runs to the end of), around their own tick: a wrapper of the node's
``tick`` generator, installed in the loop's thread and taken off when the node is no longer watched, so that
the nodes nobody watches tick as without a controller. It can stop the run

- between ticks (``pause``, ``step``: one tick, then stop again);
- before a node starts (a breakpoint ``when="before"``: the tick stands still just before the node is ticked
  from a status other than RUNNING) or after it ends (``"after"``: once its tick returned SUCCESS or FAILURE
  and the trace recorded it, before anything else is ticked), in the middle of a tick;
- when a node it was told to finish ends (``finish``; a node halted by its parent ends too).

Stopped, it blocks the loop's thread: the robot is not advanced, so the simulated cell takes no physics step
and the robot's clock stands still. Commands come from any thread (the live page's server, a test) through a
queue that the loop's thread alone reads, at the checkpoints, so the tree is only ever touched by the thread
that ticks it. A forced node (:meth:`RunController.force`) returns the given status instead of running (a
running one is halted first: a moving skill stops the robot), once or every time.

Trace events (through the loop's sink): ``paused`` (``node``, ``when``, ``reason``), ``resumed`` (``how``),
``forced`` (``node``, ``status``, ``once``). A run nobody stops and nothing forces writes none of them, and
ticks exactly as without a controller.
"""

from __future__ import annotations

import queue
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from typing import Any

import py_trees

from skilldsl.errors import UserError
from skilldsl.lang.errors import did_you_mean

Status = py_trees.common.Status
#: where a breakpoint stops: before the node starts, or after it ends
BREAK_WHEN = ("before", "after")
#: the results a node can be forced to
FORCED_STATUSES = ("SUCCESS", "FAILURE")
#: how long a stopped loop waits for a command before it looks again (Ctrl-C is served in between) [s]
_POLL = 0.2


class HaltRequested(Exception):  # noqa: N818 - a request, not an error
    """Raised in the loop's thread when the controller is told to halt: the runtime halts the tree (running
    skills stop the robot) and ends the run with FAILURE, the reason being the message."""


@dataclass(frozen=True)
class Breakpoint:
    """Stop ``when`` (:data:`BREAK_WHEN`) the node at trace path ``node`` starts or ends."""

    node: str
    when: str = "before"

    def __post_init__(self):
        if self.when not in BREAK_WHEN:
            raise ValueError(f"a breakpoint is {' or '.join(BREAK_WHEN)} its node, not {self.when!r}")


@dataclass(frozen=True)
class Force:
    """The node at trace path ``node`` returns ``status`` (:data:`FORCED_STATUSES`) instead of running; ``once``:
    only the next time it is ticked."""

    node: str
    status: str
    once: bool = False

    def __post_init__(self):
        if self.status not in FORCED_STATUSES:
            raise ValueError(f"a node is forced to {' or '.join(FORCED_STATUSES)}, not {self.status!r}")


@dataclass(frozen=True)
class Stop:
    """Where a run stands still: at ``node`` (``when`` before/after), or between ticks (``node`` None, ``when``
    ``"tick"``), and why; ``t`` [s of robot time] and ``tick`` of the run."""

    node: str | None
    when: str
    reason: str
    t: float
    tick: int

    def to_dict(self) -> dict[str, Any]:
        return {"node": self.node, "when": self.when, "reason": self.reason, "t": self.t, "tick": self.tick}


def parse_breakpoint(text: str) -> Breakpoint:
    """``NODE_PATH`` or ``NODE_PATH:after`` (``:before`` too) -> :class:`Breakpoint`; ValueError if malformed."""
    path, _, when = text.rpartition(":") if text.rsplit(":", 1)[-1] in BREAK_WHEN else (text, "", "before")
    if not path.strip():
        raise ValueError(f"expected NODE_PATH[:after], not {text!r}")
    return Breakpoint(path.strip(), when)


def parse_force(text: str) -> Force:
    """``NODE_PATH=FAILURE|SUCCESS[:once]`` -> :class:`Force`; ValueError if malformed."""
    path, equals, result = text.rpartition("=")
    status, _, once = result.partition(":")
    if not equals or not path.strip() or status.strip().upper() not in FORCED_STATUSES or once not in ("", "once"):
        raise ValueError(f"expected NODE_PATH=FAILURE|SUCCESS[:once], not {text!r}")
    return Force(path.strip(), status.strip().upper(), once == "once")


class RunController:
    """Breakpoints, stepping and forced results of one run (see the module doc).

    ``breakpoints`` and ``forces`` are set before the run; ``marked`` also stops at the nodes a task file
    marks with ``@break`` (the compiled behaviour's ``breakpoint`` attribute). ``on_stop(controller, stop)`` is
    called in the loop's thread each time the run stops, before it waits for a command (a test can step from
    there without another thread). ``listeners`` are called with :meth:`state` in the loop's thread whenever it
    changes (the live page's server).
    """

    def __init__(self, breakpoints: Iterable[Breakpoint] = (), forces: Iterable[Force] = (), marked: bool = False,
                 on_stop: Callable[[RunController, Stop], None] | None = None) -> None:
        self.breakpoints: dict[str, set[str]] = {}
        for point in breakpoints:
            self.breakpoints.setdefault(point.node, set()).add(point.when)
        self.forces: dict[str, Force] = {force.node: force for force in forces}
        self.marked = marked
        self.on_stop = on_stop
        self.listeners: list[Callable[[dict[str, Any]], None]] = []
        #: called once before the first tick (``--live-wait``: until a viewer has connected)
        self.before_start: Callable[[], None] | None = None
        self.stopped: Stop | None = None
        self._commands: queue.SimpleQueue = queue.SimpleQueue()
        self._mode = "run"           # run | pause (at the next tick) | step | finish
        self._target: str | None = None   # the node ``finish`` waits for
        self._target_started = False
        self._paths: dict[Any, str] = {}
        self._nodes: dict[str, Any] = {}
        self._own_ticks: dict[Any, Any] = {}   # the watched nodes (wrapped) -> their own instance tick, if any
        #: a stop due after a node that ended, (path, reason): the loop serves it once the trace has the end
        self.stop_due: tuple[str, str] | None = None
        self._emit: Callable[[dict[str, Any]], None] = lambda event: None
        self._flush: Callable[[], None] = lambda: None
        self._clock: Callable[[], tuple[float, int]] = lambda: (0.0, 0)

    # -- commands (any thread) ---------------------------------------------------------------------------------
    def pause(self) -> None:
        """Stop before the next tick."""
        self._commands.put(("pause",))

    def step(self) -> None:
        """Run one tick (the rest of this one, when stopped at a node), then stop again."""
        self._commands.put(("step",))

    def finish(self, node: str | None = None) -> None:
        """Run until ``node`` ends (default: the node where the run stands, else the deepest running one)."""
        self._commands.put(("finish", node))

    def resume(self) -> None:
        self._commands.put(("resume",))

    def halt(self) -> None:
        """Halt the tree (running skills stop the robot): the run ends with FAILURE."""
        self._commands.put(("halt",))

    def set_breakpoint(self, node: str, when: str = "before", on: bool = True) -> None:
        Breakpoint(node, when)   # checks when
        self._commands.put(("break", node, when, on))

    def force(self, node: str, status: str | None, once: bool = False) -> None:
        """Force ``node`` to ``status`` (None: stop forcing it)."""
        if status is not None:
            Force(node, status, once)   # checks the status
        self._commands.put(("force", node, status, once))

    def state(self) -> dict[str, Any]:
        """What the live page shows of the controller: where it stands, the breakpoints and the forces."""
        return {"stopped": None if self.stopped is None else self.stopped.to_dict(),
                "breakpoints": [{"node": node, "when": when} for node, whens in sorted(self.breakpoints.items())
                                for when in BREAK_WHEN if when in whens],
                "forces": [{"node": f.node, "status": f.status, "once": f.once}
                           for f in sorted(self.forces.values(), key=lambda f: f.node)]}

    # -- the loop's side ---------------------------------------------------------------------------------------
    def check(self, paths: dict[Any, str]) -> None:
        """Refuse breakpoints and forces on paths the tree does not have (``paths``: node id -> trace path, as
        :func:`skilldsl.runtime.trace.node_paths` gives them); a UserError with a did-you-mean hint."""
        known = set(paths.values())
        for path in [*self.breakpoints, *self.forces]:
            if path not in known:
                raise UserError(unknown_node(path, known))

    def attach(self, root: py_trees.behaviour.Behaviour, paths: dict[Any, str], emit: Callable[[dict], None],
               clock: Callable[[], tuple[float, int]], flush: Callable[[], None] | None = None) -> None:
        """Watch the tree of ``root`` (``paths``: node id -> trace path); ``emit`` writes trace events, ``clock()``
        gives the run's (time, tick), ``flush()`` emits what the tick did so far (its blackboard writes) before
        the run stops in the middle of it."""
        self.check(paths)
        self._emit, self._clock = emit, clock
        self._flush = flush or self._flush
        self._nodes = {paths[node.id]: node for node in root.iterate()}
        self._paths = {node: path for path, node in self._nodes.items()}
        if self.marked:
            for path, node in self._nodes.items():
                when = getattr(node, "breakpoint", None)
                if when in BREAK_WHEN:
                    self.breakpoints.setdefault(path, set()).add(when)
        self._rewatch()
        self._changed()

    def detach(self) -> None:
        """Give the nodes their own ``tick`` back."""
        for node in list(self._own_ticks):
            self._unwrap(node)

    def before_tick(self) -> None:
        """At the top of every tick: apply the commands that came in; stop if told to (blocks)."""
        if self.before_start is not None:
            gate, self.before_start = self.before_start, None
            gate()
        if not self._commands.empty():
            self._apply_commands()
        if self._mode in ("pause", "step"):
            self._stop(None, "tick", "paused" if self._mode == "pause" else "stepped one tick")
        elif self._mode == "finish" and self._target is not None:
            node = self._nodes[self._target]
            if node.status == Status.RUNNING:
                self._target_started = True
            elif self._target_started:   # halted by its parent (an end the node's own tick did not see)
                self._stop(None, "tick", f"'{self._target}' ended ({node.status.name})")

    # -- node-level checkpoints --------------------------------------------------------------------------------
    def serve_stop(self) -> None:
        """Stop after the node that ended (:attr:`stop_due`): called by the loop once the trace recorded it."""
        (path, reason), self.stop_due = self.stop_due, None
        self._stop(path, "after", reason)

    def _controlled_tick(self, node, own_tick) -> Callable[[], Iterator]:
        def tick() -> Iterator[py_trees.behaviour.Behaviour]:
            path = self._paths[node]
            if node.status != Status.RUNNING and "before" in self.breakpoints.get(path, ()):
                self._stop(path, "before", "breakpoint")
            force = self.forces.get(path)
            if force is not None:
                self._apply_force(node, path, force)
                ticks = iter((node,))
            else:
                ticks = own_tick()
            for ticked in ticks:
                if ticked is node and node.status in (Status.SUCCESS, Status.FAILURE):
                    self._note_end(path, node)
                yield ticked

        return tick

    def _note_end(self, path: str, node) -> None:
        """A watched node ended: stop after it once the trace has its end. Not here: its parent does not resume
        the node's tick after taking its status (py_trees' composites return there), and the trace records
        the node only when the loop receives it; the loop serves :attr:`stop_due` right after that."""
        if "after" in self.breakpoints.get(path, ()):
            self.stop_due = (path, "breakpoint")
        elif self._mode == "finish" and self._target == path:
            self.stop_due = (path, f"'{path}' ended ({node.status.name})")

    def _apply_force(self, node, path: str, force: Force) -> None:
        if node.status == Status.RUNNING:
            node.stop(Status.INVALID)   # halts it and its children: a moving skill stops the robot
        node.status = Status[force.status]
        node.feedback_message = f"forced {force.status}" + (" (once)" if force.once else "")
        t, tick = self._clock()
        self._emit({"event": "forced", "t": t, "tick": tick, "node": path, "status": force.status,
                    "once": force.once})
        if force.once:
            del self.forces[path]
            self._rewatch()
            self._changed()

    # -- stopping ----------------------------------------------------------------------------------------------
    def _stop(self, node: str | None, when: str, reason: str) -> None:
        """Stand still until told to go on (the loop's thread blocks here); raises HaltRequested on halt."""
        self._flush()
        t, tick = self._clock()
        self.stopped = Stop(node, when, reason, t, tick)
        self._mode, self._target = "run", None
        self._emit({"event": "paused", "t": t, "tick": tick, "node": node, "when": when, "reason": reason})
        self._changed()
        if self.on_stop is not None:
            self.on_stop(self, self.stopped)
        how = None
        while how is None:
            try:
                command = self._commands.get(timeout=_POLL)
            except queue.Empty:
                continue
            how = self._command(command)
        stopped, self.stopped = self.stopped, None
        self._emit({"event": "resumed", "t": t, "tick": tick, "how": how})
        self._changed()
        if how == "halt":
            raise HaltRequested(f"halted at '{stopped.node}'" if stopped.node else "halted")

    def _apply_commands(self) -> None:
        while not self._commands.empty():
            how = self._command(self._commands.get_nowait())
            if how == "halt":
                raise HaltRequested("halted")

    def _command(self, command: tuple) -> str | None:
        """Apply one command; returns how a stopped run goes on (None: it stays where it is)."""
        verb, *args = command
        if verb == "break":
            node, when, on = args
            whens = self.breakpoints.setdefault(node, set())
            whens.add(when) if on else whens.discard(when)
            if not whens:
                del self.breakpoints[node]
        elif verb == "force":
            node, status, once = args
            if status is None:
                self.forces.pop(node, None)
            else:
                self.forces[node] = Force(node, status, once)
        elif verb == "finish":
            self._mode, self._target = "finish", self._finish_target(args[0])
            self._target_started = False
        elif verb in ("pause", "step"):
            self._mode = verb
        elif verb == "resume":
            self._mode = "run"
        elif verb == "halt":
            pass
        if verb in ("break", "force", "finish"):
            self._rewatch()
        self._changed()
        if verb in ("step", "resume", "halt") or (verb == "finish" and self._target is not None):
            return verb
        return None

    def _finish_target(self, node: str | None) -> str | None:
        """The node ``finish`` runs to: the one named (if the tree has it), where the run stands, or the
        deepest running node (None: nothing to finish, the run stays)."""
        if node is not None:
            return node if node in self._nodes else None
        if self.stopped is not None and self.stopped.node is not None and self.stopped.when == "before":
            return self.stopped.node
        running = [path for path, n in self._nodes.items() if n.status == Status.RUNNING]
        return max(running, key=lambda path: path.count("/"), default=None)

    def _rewatch(self) -> None:
        """Wrap the tick of every node with a breakpoint, a force or that ``finish`` waits for; unwrap the rest
        (a wrapper running now, the run stopped inside it, goes on: the change counts from the next tick)."""
        paths = set(self.breakpoints) | set(self.forces) | ({self._target} if self._target else set())
        watched = {self._nodes[path] for path in paths if path in self._nodes}
        for node in watched - self._own_ticks.keys():
            self._own_ticks[node] = node.__dict__.get("tick")
            node.tick = self._controlled_tick(node, node.tick)
        for node in self._own_ticks.keys() - watched:
            self._unwrap(node)

    def _unwrap(self, node) -> None:
        own = self._own_ticks.pop(node)
        if own is None:
            node.__dict__.pop("tick", None)
        else:
            node.tick = own

    def _changed(self) -> None:
        if self.listeners:
            state = self.state()
            for listener in self.listeners:
                listener(state)


def unknown_node(path: str, known: Iterable[str]) -> str:
    """``no node 'x' in the tree`` with a did-you-mean hint: the one path ending in ``path``, or the closest."""
    known = sorted(known)
    ending = [p for p in known if p.endswith("/" + path)]   # a path given without its ancestors
    hint = f"did you mean '{ending[0]}'?" if len(ending) == 1 else did_you_mean(path, known)
    message = f"no node '{path}' in the tree (give its path as the trace names it, e.g. '{known[0]}/...')"
    return message + (f"; {hint}" if hint else "")
