"""Decorators that py_trees does not have in the form a robot needs.

py_trees' own :class:`py_trees.decorators.Timeout` measures wall time; a task's timeout is in robot-clock
time (simulation time in simulation), so that a run is the same however fast the computer is.
"""

from __future__ import annotations

from typing import Any

import py_trees

from skilldsl.nodes.context import RunContext

Status = py_trees.common.Status


class RobotClockDecorator(py_trees.decorators.Decorator):
    """A decorator timed by the robot clock: ``duration`` seconds, the clock from ``setup(context=...)``.
    ``what`` names the decorator in messages; ``zero_allowed`` says whether a zero duration makes sense."""

    what = "decorator"
    zero_allowed = False

    def __init__(self, name: str, child: py_trees.behaviour.Behaviour, duration: float):
        super().__init__(name=name, child=child)
        if not (duration >= 0 if self.zero_allowed else duration > 0):
            rule = "cannot be negative" if self.zero_allowed else "must be positive"
            raise ValueError(f"{self.what} {rule}, got {duration}")
        self.duration = float(duration)
        self.context: RunContext | None = None

    def setup(self, **kwargs: Any) -> None:
        context = kwargs.get("context")
        if not isinstance(context, RunContext):
            raise RuntimeError(f"{self.what} '{self.name}' needs setup(context=RunContext(...)) for the robot clock")
        self.context = context


class RobotClockDelay(RobotClockDecorator):
    """RUNNING for ``duration`` seconds of robot time after it starts, then ticks the child and answers its
    status (BT.CPP's Delay). The child is not ticked during the delay."""

    what = "delay"
    zero_allowed = True
    start = 0.0

    def initialise(self) -> None:
        self.start = self.context.robot.time
        self.feedback_message = ""

    def tick(self):
        if self.status is not Status.RUNNING:
            self.initialise()
        if self.context.robot.time < self.start + self.duration - 1e-9:
            self.feedback_message = f"{self.start + self.duration - self.context.robot.time:.2f} s to wait"
            self.status = Status.RUNNING
            yield self
            return
        self.feedback_message = ""
        yield from super().tick()

    def update(self) -> Status:
        return self.decorated.status


class RobotClockCooldown(RobotClockDecorator):
    """Ticks the child and answers its status; after the child ended (SUCCESS or FAILURE), FAILURE without
    ticking it until ``duration`` seconds of robot time have passed. A halted child starts no cooldown."""

    what = "cooldown"
    ready_at = float("-inf")

    def tick(self):
        now = self.context.robot.time
        if self.status is not Status.RUNNING and now < self.ready_at - 1e-9:
            self.feedback_message = f"{self.ready_at - now:.2f} s of cooldown left"
            self.stop(Status.FAILURE)
            self.status = Status.FAILURE
            yield self
            return
        self.feedback_message = ""
        yield from super().tick()

    def update(self) -> Status:
        status = self.decorated.status
        if status in (Status.SUCCESS, Status.FAILURE):
            self.ready_at = self.context.robot.time + self.duration
        return status


class RobotClockTimeout(RobotClockDecorator):
    """FAILURE, with the child halted, when the child is still RUNNING ``duration`` seconds of robot time
    after it started; otherwise the child's status. The clock comes from ``setup(context=...)``."""

    what = "timeout"
    deadline = float("inf")

    def initialise(self) -> None:
        self.deadline = self.context.robot.time + self.duration
        self.feedback_message = ""

    def update(self) -> Status:
        child_status = self.decorated.status
        now = self.context.robot.time
        if child_status is Status.RUNNING and now >= self.deadline - 1e-9:
            self.feedback_message = f"timed out after {self.duration:g} s"
            self.decorated.stop(Status.INVALID)
            return Status.FAILURE
        if child_status is Status.RUNNING:
            self.feedback_message = f"{self.deadline - now:.2f} s left"
        else:
            self.feedback_message = ""
        return child_status
