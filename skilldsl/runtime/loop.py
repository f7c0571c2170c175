"""The tick loop: a compiled tree run against a robot on the robot's own clock, with a JSON-lines trace.

:func:`run` ticks a py_trees :class:`~py_trees.trees.BehaviourTree` from the root at a fixed frequency of
robot time: tick, then ``robot.advance(period)``, until the root is SUCCESS or FAILURE or a time limit is
reached (the tree is then halted: running skills stop the robot). Ctrl-C (and SIGTERM in the CLI) halts the
tree the same way and re-raises ``KeyboardInterrupt`` (an exception raised by a behaviour halts the tree the
same way); the re-raised exception carries the :class:`RunResult` so far as ``run_result``. The trace
records, one JSON object per line:

- ``{"event": "start", "tree": [{"node": "root/pick", "depth": 1, "type": "SkillAction", "kind": "skill"}, ...],
  ...}`` (every node in depth-first order, children in order), then for each tick in which something happened:
- ``{"event": "status", "t": robot time [s], "tick": n, "node": "root/pick", "from": "INVALID",
  "to": "RUNNING", "message": ...}`` for every status change of every node (and every completion of an
  action, even when it ends with the same status as its previous run);
- ``{"event": "feedback", "node": ..., "message": ...}`` when a ticked node's feedback message changes while
  its status does not;
- ``{"event": "halted", "node": ..., "reason": "preempted by ...", ...}`` when a running node is stopped;
- ``{"event": "blackboard", "key": ..., "value": ..., "writer": ...}`` for every blackboard write;
- ``{"event": "summary", "status": ..., "duration": ..., "ticks": ..., "outcomes": [...]}`` at the end.

A :class:`~skilldsl.runtime.control.RunController` (``controller=``) adds ``paused``, ``resumed`` and ``forced``
events when it stops the run or forces a node (see :mod:`skilldsl.runtime.control`).
"""

from __future__ import annotations

import math
import time as wall
from collections.abc import Callable
from dataclasses import asdict
from pathlib import Path
from typing import Any

import py_trees

from skilldsl.errors import Terminated
from skilldsl.nodes.base import Leaf
from skilldsl.nodes.context import RunContext
from skilldsl.robot.base import Robot
from skilldsl.runtime.control import HaltRequested, RunController
from skilldsl.runtime.defaults import DEFAULT_MAX_TIME, DEFAULT_TICK_HZ, TICK_HZ_RANGE
from skilldsl.runtime.result import NodeOutcome, RunResult
from skilldsl.runtime.trace import TraceSink, node_paths, to_json, tree_outline

Status = py_trees.common.Status


class _Recorder(py_trees.visitors.VisitorBase):
    """Sees every node as it is ticked; turns status changes, completions and halts into trace events."""

    def __init__(self, root: py_trees.behaviour.Behaviour, context: RunContext, sink, listener=None):
        super().__init__(full=False)
        self.listener = listener
        self.context = context
        self.sink = sink
        self.paths = node_paths(root)
        self.nodes = {node.id: node for node in root.iterate()}
        self.last = {node: Status.INVALID for node in self.nodes.values()}  # keyed by node: hashing is cheap
        self.actions = {node for node in self.nodes.values() if isinstance(node, Leaf) and node.kind != "condition"}
        #: nodes whose trace status may differ from their py_trees status (SKIPPED: skilldsl.nodes.hooks)
        self.reporting = {node for node in self.nodes.values() if hasattr(type(node), "trace_status")}
        self.order = {node: index for index, node in enumerate(self.nodes.values())}  # children before parents
        self.stopped: list[py_trees.behaviour.Behaviour] = []  # nodes stopped since the last finalise
        self._own_stops = {node: node.__dict__.get("stop") for node in self.nodes.values()}
        for node in self.nodes.values():
            node.stop = self._watch_stop(node)
        self.messages = {node_id: "" for node_id in self.nodes}
        self.started: dict[Any, float] = {}
        self.outcomes: list[NodeOutcome] = []
        self.t0 = context.robot.time
        self.tick = 0
        self.halt_reason: str | None = None  # set by the runtime for halts it causes itself

    @property
    def now(self) -> float:
        return round(self.context.robot.time - self.t0, 9)

    def run(self, node: py_trees.behaviour.Behaviour) -> None:
        before, after = self.last[node], node.status
        if node in self.reporting:
            after = node.trace_status
        is_action = node in self.actions
        if after is before and not is_action:  # the common case in a reactive tree: nothing to record
            return
        if after == Status.RUNNING and before != Status.RUNNING:
            self.started[node.id] = self.now
        completed = is_action and after in (Status.SUCCESS, Status.FAILURE)
        if after != before or completed:
            self.status_event(node, before, after)
        elif node.feedback_message != self.messages[node.id]:
            self.sink({"event": "feedback", "t": self.now, "tick": self.tick, "node": self.paths[node.id],
                       "message": node.feedback_message})
        self.messages[node.id] = node.feedback_message
        if completed:
            self.outcome(node, after.name)
        self.last[node] = after

    def _watch_stop(self, node: py_trees.behaviour.Behaviour):
        """``node.stop`` that also notes the node: a node changes status without being ticked only by being
        stopped (halted, or reset by its parent), so :meth:`finalise` looks at these nodes alone and a tick
        costs what it ticks, not the size of the tree."""
        stop, stopped = node.stop, self.stopped

        def noted_stop(new_status: Status = Status.INVALID) -> None:
            stopped.append(node)
            stop(new_status)

        return noted_stop

    def detach(self) -> None:
        """Give the nodes their own ``stop`` back (a tree may be run again, by another recorder)."""
        for node, own in self._own_stops.items():
            if own is None:
                node.__dict__.pop("stop", None)
            else:
                node.stop = own

    def finalise(self) -> None:
        """After a tick: nodes not ticked whose status changed were halted (or reset by their parent)."""
        stopped = sorted(set(self.stopped), key=self.order.__getitem__)  # events in the tree's order
        self.stopped.clear()
        for node in stopped:
            node_id = node.id
            now = node.trace_status if node in self.reporting else node.status
            if now == self.last[node]:
                continue
            before = self.last[node]
            self.status_event(node, before, now)
            if before == Status.RUNNING and now == Status.INVALID:
                reason = self.halt_reason or _halt_reason(node)
                self.sink({"event": "halted", "t": self.now, "tick": self.tick, "node": self.paths[node_id],
                           "reason": reason})
                if isinstance(node, Leaf) and node.kind != "condition":
                    self.outcome(node, "HALTED", reason)
            self.last[node] = now

    def status_event(self, node, before: Status, after: Status) -> None:
        event = {"event": "status", "t": self.now, "tick": self.tick, "node": self.paths[node.id],
                 "from": before.name, "to": after.name}
        if node.feedback_message:
            event["message"] = node.feedback_message
        self.messages[node.id] = node.feedback_message
        self.sink(event)

    def outcome(self, node: Leaf, status: str, message: str | None = None) -> None:
        start = self.started.pop(node.id, self.now)
        outcome = NodeOutcome(self.paths[node.id], node.kind, status, start, self.now,
                              message if message is not None else node.feedback_message, node.source)
        self.outcomes.append(outcome)
        if self.listener is not None:
            self.listener(outcome)


def run(tree: py_trees.trees.BehaviourTree | py_trees.behaviour.Behaviour, robot: Robot | RunContext,
        tick_hz: float = DEFAULT_TICK_HZ, max_time: float | None = DEFAULT_MAX_TIME,
        trace: str | Path | None = None, metadata: dict[str, Any] | None = None,
        listener: Callable[[NodeOutcome], None] | None = None,
        monitor: Callable[[float], None] | None = None, controller: RunController | None = None,
        on_event: Callable[[dict[str, Any]], None] | None = None) -> RunResult:
    """Tick ``tree`` against ``robot`` (or a prepared :class:`RunContext`) until it ends; see the module doc.

    ``tick_hz`` [Hz] of robot time; ``max_time`` [s] of robot time (None: no limit); ``trace`` a path for
    the JSON-lines trace; ``metadata`` goes into the trace's start event; ``listener`` is called with each
    :class:`NodeOutcome` as it happens (the CLI prints skills' outcomes with it); ``monitor(t)`` is called
    after every tick with the run's time [s] (recorders sample the robot with it; it must not command it);
    ``controller`` pauses, steps and forces the run (:mod:`skilldsl.runtime.control`); ``on_event(event)`` is
    called with every trace event as it is made (the live page), with or without a trace file.
    """
    low, high = TICK_HZ_RANGE
    if not low <= tick_hz <= high:
        raise ValueError(f"tick_hz must be between {low:g} and {high:g} Hz, got {tick_hz}")
    if max_time is not None and not 0 < max_time < math.inf:
        raise ValueError(f"max_time must be a positive number of seconds, got {max_time}")
    context = robot if isinstance(robot, RunContext) else RunContext(robot)
    tree = tree if isinstance(tree, py_trees.trees.BehaviourTree) else py_trees.trees.BehaviourTree(tree)
    period = 1.0 / tick_hz
    py_trees.blackboard.Blackboard.storage.clear()
    py_trees.blackboard.Blackboard.activity_stream = None
    if trace is not None or on_event is not None:   # for the blackboard events: without a trace, no one reads them
        py_trees.blackboard.Blackboard.enable_activity_stream(maximum_size=100_000)
    if controller is not None:
        controller.check(node_paths(tree.root))
    context.start_blackboard()
    started_wall = wall.perf_counter()
    with TraceSink(trace) as file_sink:
        sink = file_sink if on_event is None else _Tee(file_sink, on_event)
        recorder = _Recorder(tree.root, context, sink, listener)
        if controller is not None:
            controller.attach(tree.root, recorder.paths, sink, lambda: (recorder.now, recorder.tick),
                              lambda: _drain_blackboard(sink, recorder))
        sink({"event": "start", "t": 0.0, "robot": type(context.robot).__name__, "tick_hz": tick_hz,
              "max_time": max_time, **(metadata or {}), "tree": tree_outline(tree.root, recorder.paths)})
        sink.flush()   # the run has begun: `tail -f` of the trace sees it
        reason = ""
        try:
            tree.setup(context=context)   # loads models: seconds, in which a SIGTERM still gets a whole trace
            while True:
                recorder.tick = tree.count
                if controller is not None:
                    controller.before_tick()
                _tick(tree, recorder, controller)
                _drain_blackboard(sink, recorder)
                sink.flush()   # written as they came; synced to disk now and then
                if monitor is not None:
                    monitor(recorder.now)
                if tree.root.status in (Status.SUCCESS, Status.FAILURE):
                    reason = _end_reason(tree.root)
                    break
                if max_time is not None and recorder.now >= max_time - 1e-9:
                    reason = f"time limit of {max_time:g} s reached"
                    _halt(tree, recorder, sink, reason)
                    break
                context.robot.advance(period)
        except HaltRequested as request:   # told to halt by the controller: an ordinary end, with FAILURE
            reason = str(request)
            _halt(tree, recorder, sink, reason)
        except BaseException as error:  # Ctrl-C, or an error in a behaviour: stop the robot, then re-raise
            reason = _interruption_reason(error)
            _halt(tree, recorder, sink, reason)
            error.run_result = _summary(sink, recorder, tree, "FAILURE", reason, trace, started_wall)
            raise
        finally:
            py_trees.blackboard.Blackboard.activity_stream = None
            recorder.detach()
            if controller is not None:
                controller.detach()
        status = "SUCCESS" if tree.root.status == Status.SUCCESS else "FAILURE"
        return _summary(sink, recorder, tree, status, reason, trace, started_wall)


class _Tee:
    """The trace sink that also hands every event to ``on_event`` (the live page hooks the event stream)."""

    def __init__(self, sink: TraceSink, on_event: Callable[[dict[str, Any]], None]):
        self.sink, self.on_event = sink, on_event

    def __call__(self, event: dict[str, Any]) -> None:
        self.sink(event)
        self.on_event(event)

    def flush(self) -> None:
        self.sink.flush()


def _interruption_reason(error: BaseException) -> str:
    if isinstance(error, Terminated):
        return "interrupted (SIGTERM)"
    if isinstance(error, KeyboardInterrupt):
        return "interrupted (Ctrl-C)"
    return f"error: {type(error).__name__}: {error}"


def _tick(tree: py_trees.trees.BehaviourTree, recorder: _Recorder, controller: RunController | None = None) -> None:
    """Tick the tree once, the recorder seeing every ticked node (and the controller stopping after one that
    ended, once the recorder has seen it). py_trees' ``BehaviourTree.tick`` walks the whole tree after each
    tick (for "full" visitors); without visitors or handlers of the caller's that walk is skipped."""
    if tree.visitors or tree.pre_tick_handlers or tree.post_tick_handlers:
        if recorder not in tree.visitors:
            tree.add_visitor(recorder)
            if controller is not None:
                tree.add_visitor(_StopsAfterNodes(controller))
        tree.tick()
        return
    for node in tree.root.tick():
        recorder.run(node)
        if controller is not None and controller.stop_due is not None:
            controller.serve_stop()
    recorder.finalise()
    tree.count += 1


class _StopsAfterNodes(py_trees.visitors.VisitorBase):
    """For trees ticked with py_trees' own ``tick`` (the caller's visitors): the controller's stop after a node
    that ended, served after the recorder (an earlier visitor) saw it."""

    def __init__(self, controller: RunController):
        super().__init__(full=False)
        self.controller = controller

    def run(self, node: py_trees.behaviour.Behaviour) -> None:
        if self.controller.stop_due is not None:
            self.controller.serve_stop()


def _halt(tree, recorder: _Recorder, sink, reason: str) -> None:
    """Stop the whole tree (running skills stop the robot) and record why."""
    recorder.halt_reason = reason
    tree.root.stop(Status.INVALID)
    recorder.finalise()
    recorder.halt_reason = None
    _drain_blackboard(sink, recorder)


def _summary(sink, recorder: _Recorder, tree, status: str, reason: str, trace, started_wall: float) -> RunResult:
    node_status = {recorder.paths[n.id]: recorder.last[n].name for n in tree.root.iterate()}
    result = RunResult(status=status, duration=recorder.now, ticks=tree.count, reason=reason,
                       outcomes=list(recorder.outcomes), node_status=node_status,
                       trace_path=None if trace is None else str(trace),
                       wall_time=wall.perf_counter() - started_wall)
    sink({"event": "summary", "t": result.duration, "status": status, "reason": reason,
          "duration": result.duration, "ticks": result.ticks,
          "outcomes": [asdict(o) for o in result.outcomes]})
    return result


def _drain_blackboard(sink, recorder: _Recorder) -> None:
    stream = py_trees.blackboard.Blackboard.activity_stream
    if stream is None:
        return
    for item in stream.data:
        if item.activity_type in (py_trees.blackboard.ActivityType.WRITE.value,
                                  py_trees.blackboard.ActivityType.INITIALISED.value):
            sink({"event": "blackboard", "t": recorder.now, "tick": recorder.tick, "key": item.key,
                  "value": to_json(item.current_value), "writer": item.client_name})
    stream.clear()


def _end_reason(root: py_trees.behaviour.Behaviour) -> str:
    """Why the tree failed: the deepest node on the failing path and its message ("" on success)."""
    if root.status != Status.FAILURE:
        return ""
    node = root
    while node.children:
        failed = getattr(node, "current_child", None)
        if failed is None or failed.status != Status.FAILURE:
            failed = next((c for c in reversed(node.children) if c.status == Status.FAILURE), None)
        if failed is None:
            break
        node = failed
    message = f": {node.feedback_message}" if node.feedback_message else ""
    return f"'{node.name}' failed{message}"


def _halt_reason(node: py_trees.behaviour.Behaviour) -> str:
    """Why ``node`` was stopped: the nearest ancestor that ended (and how), or the sibling that took over."""
    child, parent = node, node.parent
    while parent is not None and parent.status == Status.INVALID:
        child, parent = parent, parent.parent
    if parent is None:
        return "tree halted"
    if parent.status == Status.RUNNING:
        current = getattr(parent, "current_child", None)
        if current is not None and current is not child:
            return f"preempted by '{current.name}' ({current.status.name}) in '{parent.name}'"
        return f"restarted by '{parent.name}'"
    current = getattr(parent, "current_child", None)
    if parent.feedback_message:
        detail = f": {parent.feedback_message}"
    elif current is not None and current is not child:
        detail = f" ('{current.name}' {current.status.name})"
    else:
        detail = ""
    return f"'{parent.name}' ended with {parent.status.name}{detail}"


