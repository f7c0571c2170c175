"""Evaluation of checked expressions against an environment (perception, blackboard, parameters).

``env`` is any object with these methods (the compiler's :class:`skilldsl.nodes.context.Environment` is one):

- ``param(name)`` -> value, raising KeyError when ``name`` is not a parameter (then it names a marker);
- ``marker_pose(name)`` -> :class:`~skilldsl.geometry.Pose`; ``blackboard(name)`` -> value;
- optional: ``marker_visible(name)``, ``holding()``, ``force()``/``torque()`` (3,) arrays [N, N m],
  ``particles_in(pose, half_extents)`` (a count), ``tilt(name)`` and ``held_tilt()`` [rad], ``held_offset()``
  (3,) [m], ``contact()`` (the unexpected wrist force since the current motion began [N]),
  ``tcp_pose()``, ``predicate(name, args)`` for user-registered predicates.

Values: numbers are floats in SI units, vectors (3,) float arrays, poses ``Pose``, markers their names
(str), strings str, bools bool.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from skilldsl.errors import UserError
from skilldsl.geometry import Pose, spiral_point
from skilldsl.lang import ast

#: the last point ``spiral()`` computes: each costs a step along the arc, and a search needs tens
MAX_SPIRAL_INDEX = 100_000
_AXES = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}


class EvaluationError(UserError):
    """An expression that cannot be evaluated (division by zero, a value of the wrong type at run time)."""

    def __init__(self, message: str, span: ast.Span | None = None):
        super().__init__(message, *((span.path, span.line, span.column) if span else ()))


def evaluate(expr: ast.Expr, env) -> Any:
    """The value of ``expr`` in ``env`` (see the module docstring for value representations)."""
    method = _EVALUATORS.get(type(expr))
    if method is None:
        raise EvaluationError(f"cannot evaluate {type(expr).__name__}", expr.span)
    return method(expr, env)


def _number(e: ast.Number, env) -> float:
    return e.si


def _name(e: ast.Name, env):
    try:
        return env.param(e.name)
    except KeyError:
        return e.name  # a marker (validation guarantees the name is declared)


def _vector(e: ast.Vector, env) -> np.ndarray:
    return np.array([_as_float(evaluate(i, env), i) for i in e.items], dtype=float)


def _as_float(value, e) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float | np.floating | np.integer):
        raise EvaluationError(f"expected a number, got {value!r}", e.span)
    return float(value)


def _unary(e: ast.Unary, env):
    value = evaluate(e.operand, env)
    if e.op == "not":
        return not bool(value)
    return -np.asarray(value, dtype=float) if isinstance(value, np.ndarray) else -_as_float(value, e)


def _binary(e: ast.Binary, env):
    if e.op == "and":
        return bool(evaluate(e.left, env)) and bool(evaluate(e.right, env))
    if e.op == "or":
        return bool(evaluate(e.left, env)) or bool(evaluate(e.right, env))
    left, right = evaluate(e.left, env), evaluate(e.right, env)
    if e.op in ("==", "!="):
        equal = bool(np.all(np.isclose(left, right))) if _numeric(left) and _numeric(right) else left == right
        return equal if e.op == "==" else not equal
    if e.op in ("<", "<=", ">", ">="):
        a, b = _as_float(left, e.left), _as_float(right, e.right)
        return {"<": a < b, "<=": a <= b, ">": a > b, ">=": a >= b}[e.op]
    a, b = _arith(left, e.left), _arith(right, e.right)
    if e.op == "+":
        return a + b
    if e.op == "-":
        return a - b
    if e.op == "*":
        return a * b
    if np.any(np.asarray(b) == 0):
        raise EvaluationError("division by zero", e.span)
    return a / b


def _numeric(value) -> bool:
    return isinstance(value, int | float | np.ndarray | np.floating) and not isinstance(value, bool)


def _arith(value, e):
    if isinstance(value, np.ndarray):
        return value.astype(float)
    if isinstance(value, list | tuple):
        return np.asarray(value, dtype=float)
    return _as_float(value, e)


def _call(e: ast.Call, env):
    args = [evaluate(a, env) for a in e.args]
    f = e.function
    if f == "pose":
        return _pose(args, e, env)
    if f == "tcp":
        return env.tcp_pose()
    if f in ("force", "torque"):
        return np.asarray(getattr(env, f)(), dtype=float)
    if f == "norm":
        return float(np.linalg.norm(_arith(args[0], e)))
    if f == "distance":
        a, b = (x.position if isinstance(x, Pose) else _arith(x, e) for x in args)
        return float(np.linalg.norm(a - b))
    if f == "abs":
        return abs(_as_float(args[0], e))
    if f in ("min", "max"):
        a, b = (_arith(x, e) for x in args)
        result = np.minimum(a, b) if f == "min" else np.maximum(a, b)
        return float(result) if np.ndim(result) == 0 else result
    if f == "clip":
        value, low, high = _arith(args[0], e), _as_float(args[1], e), _as_float(args[2], e)
        if low > high:
            raise EvaluationError(f"clip() bounds are reversed: {low:g} > {high:g}", e.span)
        result = np.clip(value, low, high)
        return float(result) if np.ndim(result) == 0 else result
    if f == "clip_norm":
        return _clip_norm(_arith(args[0], e), _as_float(args[1], e), e)
    if f == "spiral":
        heading = _arith(args[3], e) if len(args) == 4 else None
        return _spiral(*(_as_float(a, e) for a in args[:3]), heading, e)
    if f == "near":
        distance, angle = args[0].distance_to(args[1])
        return bool(distance <= args[2] and np.radians(angle) <= args[3])
    if f == "force_above":
        return bool(np.linalg.norm(np.asarray(env.force(), dtype=float)) > args[0])
    if f == "holding" and hasattr(env, "holding"):
        return bool(env.holding())
    if f == "marker_visible" and hasattr(env, "marker_visible"):
        return bool(env.marker_visible(args[0]))
    if f == "particles_in":
        return float(env.particles_in(args[0], _arith(args[1], e)))
    if f == "tilt":
        return float(env.tilt(args[0]))
    if f == "held_tilt":
        return float(env.held_tilt())
    if f == "held_offset":
        return np.asarray(env.held_offset(), dtype=float)
    if f == "contact":
        return bool(env.contact() > _as_float(args[0], e))
    return bool(env.predicate(f, args))


def _clip_norm(vector: np.ndarray, bound: float, e) -> np.ndarray:
    """``vector`` scaled down to length ``bound`` if longer (its direction kept)."""
    if bound < 0:
        raise EvaluationError(f"clip_norm() needs a bound >= 0, got {bound:g}", e.span)
    length = float(np.linalg.norm(vector))
    return vector * (bound / length) if length > bound else vector


def _spiral(index: float, pitch: float, step: float, heading: np.ndarray | None, e) -> np.ndarray:
    """Point ``index`` of the Archimedean spiral of ``pitch`` whose points are ``step`` apart, as (x, y, 0); with
    a ``heading`` (its xy not zero), the spiral turned so that its first point lies that way."""
    if index < 0 or index != int(index):
        raise EvaluationError(f"spiral() needs a point index 0, 1, 2, ..., got {index:g}", e.span)
    if pitch <= 0 or step <= 0:
        raise EvaluationError(f"spiral() needs a pitch and a step > 0, got {pitch:g} and {step:g}", e.span)
    if index > MAX_SPIRAL_INDEX:
        raise EvaluationError(f"spiral() point {index:g}: at most {MAX_SPIRAL_INDEX} points", e.span)
    point = spiral_point(int(index), pitch, step)
    if heading is not None and np.hypot(heading[0], heading[1]) > 0:
        first = spiral_point(1, pitch, step)
        turn = np.arctan2(heading[1], heading[0]) - np.arctan2(first[1], first[0])
        c, s = np.cos(turn), np.sin(turn)
        point = np.array([c * point[0] - s * point[1], s * point[0] + c * point[1]])
    return np.append(point, 0.0)


def _conditional(e: ast.Conditional, env):
    return evaluate(e.then if bool(evaluate(e.condition, env)) else e.otherwise, env)


def _pose(args, e, env) -> Pose:
    if isinstance(args[0], str):
        return env.marker_pose(args[0])
    if isinstance(args[0], Pose):
        return args[0]
    position = _arith(args[0], e)
    if len(args) == 1:
        return Pose(position)
    from scipy.spatial.transform import Rotation

    return Pose.from_rotation(position, Rotation.from_euler("xyz", _arith(args[1], e)))


def _method(e: ast.Method, env) -> Pose:
    pose = evaluate(e.receiver, env)
    if not isinstance(pose, Pose):
        raise EvaluationError(f".{e.method}() needs a pose, got {pose!r}", e.span)
    if e.method in ("offset", "offset_world"):
        values = [evaluate(a, env) for a in e.args]
        offset = _arith(values[0], e) if len(values) == 1 else np.array([_as_float(v, e) for v in values])
        return pose.translated(offset, "world" if e.method == "offset_world" else "local")
    axis_expr, angle_expr = e.args
    if isinstance(axis_expr, ast.Name) and axis_expr.name in _AXES:
        try:
            axis = _arith(env.param(axis_expr.name), axis_expr)
        except KeyError:
            axis = np.array(_AXES[axis_expr.name])
    else:
        axis = _arith(evaluate(axis_expr, env), axis_expr)
    if not np.linalg.norm(axis) > 0:
        raise EvaluationError("rotation axis has zero length", axis_expr.span)
    angle = _as_float(evaluate(angle_expr, env), angle_expr)
    return pose.rotated(axis, angle, "world" if e.method == "rotate_world" else "local")


def _attribute(e: ast.Attribute, env):
    value = evaluate(e.receiver, env)
    if isinstance(value, Pose):
        if e.name == "position":
            return value.position.copy()
        value = value.position
    vector = _arith(value, e)
    index = "xyz".find(e.name)
    if index < 0 or vector.shape != (3,):
        raise EvaluationError(f"no attribute '{e.name}' of {value!r}", e.span)
    return float(vector[index])


_EVALUATORS = {
    ast.Number: _number,
    ast.String: lambda e, env: e.value,
    ast.Bool: lambda e, env: e.value,
    ast.Name: _name,
    ast.Blackboard: lambda e, env: env.blackboard(e.name),
    ast.Vector: _vector,
    ast.ListExpr: lambda e, env: [evaluate(i, env) for i in e.items],
    ast.Call: _call,
    ast.Method: _method,
    ast.Attribute: _attribute,
    ast.Unary: _unary,
    ast.Binary: _binary,
    ast.Conditional: _conditional,
}
