"""Compile functions of the decorator-shaped node kinds (:mod:`skilldsl.lang.kinds`): AST -> py_trees.

Each is ``fn(compiler, node) -> py_trees.behaviour.Behaviour``, registered for its keyword with
:func:`compiles`. Counts and durations are evaluated here, once, from the task's parameters.
"""

from __future__ import annotations

import math

import py_trees

from skilldsl import nodes
from skilldsl.lang import ast
from skilldsl.lang.kinds import set_compiler
from skilldsl.nodes.decorators import RobotClockCooldown


def compiles(keyword: str):
    """Register the decorated function as the compile function of node kind ``keyword``."""

    def register(function):
        set_compiler(keyword, function)
        return function

    return register


def seconds(compiler, expr: ast.Expr | None, what: str, span, positive: bool, fallback: float) -> float:
    """A duration known before the run (``fallback`` and a diagnostic when it is not one)."""
    value = compiler.static(expr, what)
    if value is None or isinstance(value, bool) or not (float(value) > 0 if positive else float(value) >= 0):
        if value is not None:
            allowed = "a positive duration" if positive else "a duration of at least 0 s"
            compiler.reporter.error(f"{what} must be {allowed}, got {value!r}", span)
        return fallback
    return float(value)


@compiles("retry")
def compile_retry(compiler, node: ast.Retry):
    if node.forever:  # py_trees counts failures against the limit: an infinite one never stops it
        return py_trees.decorators.Retry("retry forever", compiler.node(node.child), num_failures=math.inf)
    times = compiler.count(node.times, "retry count", node.span)
    return py_trees.decorators.Retry(f"retry {times}", compiler.node(node.child), num_failures=times)


@compiles("repeat")
def compile_repeat(compiler, node: ast.Repeat):
    if node.forever:
        return py_trees.decorators.Repeat("repeat forever", compiler.node(node.child), num_success=math.inf)
    times = compiler.count(node.times, "repeat count", node.span)
    return py_trees.decorators.Repeat(f"repeat {times}", compiler.node(node.child), num_success=times)


@compiles("delay")
def compile_delay(compiler, node: ast.Delay):
    duration = seconds(compiler, node.seconds, "delay", node.span, positive=False, fallback=0.0)
    return nodes.RobotClockDelay(f"delay {duration:g} s", compiler.node(node.child), duration)


@compiles("timeout")
def compile_timeout(compiler, node: ast.Timeout):
    duration = seconds(compiler, node.seconds, "timeout", node.span, positive=True, fallback=1.0)
    return nodes.RobotClockTimeout(f"timeout {duration:g} s", compiler.node(node.child), duration)


@compiles("cooldown")
def compile_cooldown(compiler, node: ast.Cooldown):
    duration = seconds(compiler, node.seconds, "cooldown", node.span, positive=True, fallback=1.0)
    return RobotClockCooldown(f"cooldown {duration:g} s", compiler.node(node.child), duration)


@compiles("run_once")
def compile_run_once(compiler, node: ast.RunOnce):
    return py_trees.decorators.OneShot("run_once", compiler.node(node.child),
                                       policy=py_trees.common.OneShotPolicy.ON_COMPLETION)


# decorators py_trees has as they are: keyword -> py_trees class, each compiled as Class(keyword, child)
_PY_TREES_DECORATORS = {
    "keep_running_until_failure": py_trees.decorators.SuccessIsRunning,
    "invert": py_trees.decorators.Inverter,
    "force_success": py_trees.decorators.FailureIsSuccess,
    "force_failure": py_trees.decorators.SuccessIsFailure,
}


def _compile_as(keyword: str, decorator):
    def compile_decorator(compiler, node):
        return decorator(keyword, compiler.node(node.child))

    compile_decorator.__name__ = f"compile_{keyword}"
    return compile_decorator


for _keyword, _decorator in _PY_TREES_DECORATORS.items():
    compiles(_keyword)(_compile_as(_keyword, _decorator))


@compiles("look_from")
def compile_look_from(compiler, node: ast.LookFrom):
    return nodes.LookFrom("look_from", compiler.value(node.pose), source=str(node.span) if node.span else None)
