"""A parallel composite with success and failure thresholds.

py_trees' :class:`~py_trees.composites.Parallel` knows three policies (all, one, a selected set) and fails
on the first failing child. :class:`ThresholdParallel` adds the general form: SUCCESS once at least
``success`` children succeeded, FAILURE once at least ``failure`` children failed (default: as soon as
``success`` can no longer be reached). Actions that finished are not ticked again until the parallel
itself finishes; the ones still running are then halted. Conditions are re-evaluated at every tick while the
parallel runs (a condition never returns RUNNING, Table I of the skill-transfer paper), so a watching
condition such as ``not force_above(5 N)`` beside a running skill fails the parallel, and halts the skill,
the moment it turns false.
"""

from __future__ import annotations

import typing

import py_trees

Status = py_trees.common.Status


class SuccessOnThreshold(py_trees.common.ParallelPolicy.Base):
    """SUCCESS when ``success`` children succeeded; FAILURE when ``failure`` children failed."""

    def __init__(self, success: int, failure: int | None = None):
        super().__init__(synchronise=True)
        if success < 1:
            raise ValueError(f"success threshold must be at least 1, got {success}")
        if failure is not None and failure < 1:
            raise ValueError(f"failure threshold must be at least 1, got {failure}")
        self.success = int(success)
        self.failure = None if failure is None else int(failure)

    def failure_threshold(self, n_children: int) -> int:
        return self.failure if self.failure is not None else n_children - self.success + 1


class SuccessOnAll(SuccessOnThreshold):
    """``parallel all``: SUCCESS when all ``n_children`` succeeded, FAILURE at the first failure (named as
    py_trees' own policy, which is what displays show)."""

    def __init__(self, n_children: int):
        super().__init__(max(1, n_children), 1)


class SuccessOnOne(SuccessOnThreshold):
    """``parallel one``: SUCCESS at the first success, FAILURE when all ``n_children`` failed."""

    def __init__(self, n_children: int):
        super().__init__(1, max(1, n_children))


class ThresholdParallel(py_trees.composites.Parallel):
    """A :class:`~py_trees.composites.Parallel` ruled by a :class:`SuccessOnThreshold` policy."""

    def __init__(self, name: str, policy: SuccessOnThreshold,
                 children: typing.Sequence[py_trees.behaviour.Behaviour] | None = None):
        super().__init__(name=name, policy=policy, children=children)

    def validate_policy_configuration(self) -> None:
        policy = self.policy
        if not isinstance(policy, SuccessOnThreshold):
            raise RuntimeError("ThresholdParallel needs a SuccessOnThreshold policy")
        if policy.success > len(self.children):
            raise RuntimeError(f"success threshold {policy.success} exceeds the {len(self.children)} children")

    def tick(self) -> typing.Iterator[py_trees.behaviour.Behaviour]:
        self.validate_policy_configuration()
        if self.status != Status.RUNNING:
            for child in self.children:
                if child.status != Status.INVALID:
                    child.stop(Status.INVALID)
            self.current_child = None
            self.initialise()
        for child in self.children:
            if child.status in (Status.SUCCESS, Status.FAILURE) and not _watches(child):
                continue
            yield from child.tick()
        successes = sum(child.status == Status.SUCCESS for child in self.children)
        failures = sum(child.status == Status.FAILURE for child in self.children)
        new_status = Status.RUNNING
        if successes >= self.policy.success:
            new_status = Status.SUCCESS
        elif failures >= self.policy.failure_threshold(len(self.children)):
            new_status = Status.FAILURE
        self.feedback_message = f"{successes} succeeded, {failures} failed of {len(self.children)}"
        self.current_child = self.children[-1] if self.children else None
        if new_status != Status.RUNNING:
            self.stop(new_status)
        self.status = new_status
        yield self


def _watches(child: py_trees.behaviour.Behaviour) -> bool:
    """Whether ``child`` is a condition leaf, evaluated afresh at every tick of a running parallel."""
    return getattr(child, "kind", None) == "condition"
