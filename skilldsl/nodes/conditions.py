"""Condition leaves: they answer SUCCESS (true) or FAILURE (false) at once, never RUNNING (Table I).

Each condition evaluates its arguments (:data:`~skilldsl.nodes.context.Value` callables built by the
compiler from expressions) against the run's environment at every tick. A marker that is not seen or a
blackboard variable that is not set makes the condition false, with the reason in ``feedback_message``.
"""

from __future__ import annotations

import operator
from collections.abc import Callable
from typing import Any

import numpy as np
import py_trees

from skilldsl.errors import UserError
from skilldsl.geometry import Pose
from skilldsl.nodes.base import Leaf
from skilldsl.nodes.context import BlackboardKeyMissing, Constant, Environment, MarkerNotVisible, NotInView, Value

Status = py_trees.common.Status

COMPARISONS: dict[str, Callable[[Any, Any], bool]] = {
    "==": operator.eq, "!=": operator.ne, "<": operator.lt, "<=": operator.le, ">": operator.gt, ">=": operator.ge,
}
_ORDERINGS = ("<", "<=", ">", ">=")
_UNSET = object()


class Condition(Leaf):
    """Base class: subclasses implement ``check(env) -> bool`` and may set ``feedback_message``."""

    kind = "condition"

    def tick(self):
        """py_trees' ``Behaviour.tick`` for a leaf that is never RUNNING, without its per-tick debug logging:
        a reactive tree ticks every condition at every tick, so this is most of what a tick costs. Same
        calls in the same order (initialise, update, terminate), same status."""
        if self.status is not Status.RUNNING:
            self.initialise()
        new_status = self.update()
        self.terminate(new_status)
        self.status = new_status
        yield self

    def update(self) -> Status:
        env = self.context.environment()
        try:
            result = self.check(env)
        except (MarkerNotVisible, BlackboardKeyMissing, NotInView) as missing:
            return self.fail(str(missing))
        except UserError as error:  # a value of the wrong type at run time: the condition fails, located
            return self.fail(located(error, self.source))
        if not isinstance(result, (bool, np.bool_)):
            raise TypeError(f"condition '{self.name}' returned {type(result).__name__}, not bool")
        if not self.feedback_message or result:
            self.feedback_message = "true" if result else "false"
        return Status.SUCCESS if result else Status.FAILURE

    def initialise(self) -> None:
        self.feedback_message = ""

    def check(self, env: Environment) -> bool:
        raise NotImplementedError


class MarkerVisible(Condition):
    """True when perception sees marker ``marker`` now (a remembered earlier sighting does not count)."""

    def __init__(self, name: str, marker: Value, source: str | None = None):
        super().__init__(name, source)
        self.marker = marker

    def check(self, env: Environment) -> bool:
        wanted = self.marker(env)
        seen = self.context.look()
        marker_id = self.context.marker_id(wanted)
        if marker_id not in seen:
            self.feedback_message = f"marker '{wanted}' not visible"
            return False
        return True


class Holding(Condition):
    """True when the gripper is closed on an object (the robot's own gripper sensing)."""

    def check(self, env: Environment) -> bool:
        return bool(self.robot.holding())


class Near(Condition):
    """True when pose ``a`` is within ``position_tol`` [m] and ``angle_tol_deg`` [deg] of pose ``b``.

    ``a`` defaults to the TCP pose; ``angle_tol_deg`` None ignores orientation.
    """

    def __init__(self, name: str, b: Value, a: Value | None = None, position_tol: Value | float = 0.01,
                 angle_tol_deg: Value | float | None = None, source: str | None = None):
        super().__init__(name, source)
        self.a, self.b = a, b
        self.position_tol, self.angle_tol_deg = position_tol, angle_tol_deg

    def check(self, env: Environment) -> bool:
        a = self.a(env) if self.a is not None else env.tcp_pose()
        b = self.b(env)
        if not isinstance(a, Pose) or not isinstance(b, Pose):
            raise TypeError(f"near '{self.name}' compares poses")
        distance, angle = a.distance_to(b)
        position_tol = _value(self.position_tol, env)
        angle_tol = _value(self.angle_tol_deg, env)
        self.feedback_message = f"{distance * 1000:.1f} mm, {angle:.1f} deg apart"
        return distance <= position_tol and (angle_tol is None or angle <= angle_tol)


class ForceAbove(Condition):
    """True when the wrist force exceeds ``threshold`` [N]: its norm, or one ``axis`` ('x', 'y', 'z', in
    absolute value). With ``torque=True`` the torque [N m] is tested instead."""

    AXES = {"x": 0, "y": 1, "z": 2}

    def __init__(self, name: str, threshold: Value | float, axis: str | None = None, torque: bool = False,
                 source: str | None = None):
        super().__init__(name, source)
        if axis is not None and axis not in self.AXES:
            raise ValueError(f"force axis must be x, y or z, not {axis!r}")
        self.threshold, self.axis, self.torque = threshold, axis, torque

    def check(self, env: Environment) -> bool:
        wrench = np.asarray(self.robot.wrench(), dtype=float)
        vector = wrench[3:] if self.torque else wrench[:3]
        magnitude = float(np.linalg.norm(vector)) if self.axis is None else abs(float(vector[self.AXES[self.axis]]))
        threshold = float(_value(self.threshold, env))
        self.feedback_message = f"{magnitude:.2f} {'N m' if self.torque else 'N'} (threshold {threshold:g})"
        return magnitude > threshold


class BlackboardCompare(Condition):
    """True when blackboard variable ``key`` compares true with ``value`` under ``op`` (==, !=, <, <=, >, >=).

    With ``op`` None the condition is "the variable is set and truthy".
    """

    def __init__(self, name: str, key: str, op: str | None = None, value: Value | None = None,
                 source: str | None = None):
        super().__init__(name, source)
        if op is not None and op not in COMPARISONS:
            raise ValueError(f"unknown comparison {op!r} (known: {', '.join(COMPARISONS)})")
        self.key, self.op, self.value = key, op, value
        # the common reactive guard, `bb.x < 5`: an ordering against a constant number is decided from the
        # storage directly, without an Environment (any other case goes through check)
        expected = value.value if isinstance(value, Constant) else None
        self._ordering = COMPARISONS[op] if op in _ORDERINGS and type(expected) in (int, float) else None
        self._expected = expected
        self._absolute = py_trees.blackboard.Blackboard.absolute_name("/", key)

    def update(self) -> Status:
        if self._ordering is not None:
            current = py_trees.blackboard.Blackboard.storage.get(self._absolute, _UNSET)
            if type(current) in (int, float):
                result = self._ordering(current, self._expected)
                self.feedback_message = "true" if result else "false"
                return Status.SUCCESS if result else Status.FAILURE
        return super().update()

    def check(self, env: Environment) -> bool:
        current = env.blackboard(self.key)
        if self.op is None:
            return bool(current)
        expected = self.value(env)
        if self.op in ("==", "!=") and _numeric(current) and _numeric(expected):
            equal = _close(current, expected)  # numbers compare as in the expression language
            return equal if self.op == "==" else not equal
        if self.op not in ("==", "!=") and not (_real(current) and _real(expected)):
            wrong = current if not _real(current) else expected
            side = f"bb.{self.key}" if wrong is current else "the other side"
            raise UserError(f"'{self.op}' compares numbers, but {side}"
                            f" is {_show(wrong)}")
        try:
            return bool(COMPARISONS[self.op](current, expected))
        except (TypeError, ValueError):
            self.feedback_message = f"cannot compare {type(current).__name__} {self.op} {type(expected).__name__}"
            return False


class ExpressionCondition(Condition):
    """True when a boolean expression (a :data:`Value`, e.g. ``near(tcp(), pose(box), 1 cm, 10 deg) and not
    holding()``) evaluates to true."""

    def __init__(self, name: str, expression: Value, source: str | None = None):
        super().__init__(name, source)
        self.expression = expression

    def check(self, env: Environment) -> bool:
        return bool(self.expression(env))


def located(error: UserError, source: str | None) -> str:
    """``error``'s message prefixed with where it happened: its own location, else the node's ``source``."""
    where = f"{error.path}:{error.line}:{error.column}" if error.path and error.line else source
    return f"{where}: {error.message}" if where else error.message


def _show(value) -> str:
    if isinstance(value, np.ndarray):
        return "the vector (" + ", ".join(f"{x:g}" for x in value.ravel()) + ")"
    return f"{type(value).__name__} {value!r}"


def _real(value) -> bool:
    if type(value) in (int, float):  # the common case first: this runs at every tick of every comparison
        return True
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, bool)


def _value(value, env: Environment):
    return value(env) if callable(value) else value


def _numeric(value) -> bool:
    return isinstance(value, (int, float, np.ndarray, np.number)) and not isinstance(value, bool)


def _close(a, b) -> bool:
    """``np.isclose`` semantics (rtol 1e-5, atol 1e-8), without numpy's overhead for plain numbers."""
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        return abs(a - b) <= 1e-8 + 1e-5 * abs(b)
    return bool(np.all(np.isclose(a, b)))
