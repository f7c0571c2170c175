"""A task's parameters bound for a run: the robot file's defaults, then the overrides (typed and checked).

Overrides are values (``{"rows": 2}``) or text as on the command line (``"rows=2"`` items, or ``{"rows":
"2"}``), checked against the parameter's declared type and the task validated again with them
(``--param settle=2 m`` is refused where ``settle`` is a duration). A robot file's ``task_parameters``
(docs/robots.md) give defaults to the task's parameters of those names, unless an override gives them.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any

from skilldsl.errors import UserError


def overrides_of(params: Mapping[str, Any] | Iterable[str] | None) -> dict[str, Any]:
    """``params`` as a dict: ``["name=value", ...]`` (the command line's form) or a mapping."""
    if params is None:
        return {}
    if isinstance(params, Mapping):
        return dict(params)
    out = {}
    for item in params:
        name, equals, value = str(item).partition("=")
        if not equals or not name.strip():
            raise UserError(f"--param expects NAME=VALUE, got {item!r}")
        out[name.strip()] = value.strip()
    return out


def with_robot_defaults(task, arm: Any = None, keep=()):
    """``task`` with the defaults the robot file of ``arm`` (None: the default arm) gives its parameters, but
    not those named in ``keep``; a value that does not suit the parameter is the robot file's error, at the
    value."""
    from skilldsl.lang.loader import apply_overrides
    from skilldsl.sim.description import load_robot

    description = load_robot(arm)
    declared = {param.name for param in task.params}
    for default in description.task_parameters:
        if default.name not in declared or default.name in keep:
            continue
        try:
            task = apply_overrides(task, {default.name: default.value})
        except UserError as error:     # the value's message, or the task's where the value does not fit
            reason = error.message if error.path is None else str(error)
            raise UserError(f"task_parameters.{default.name}: {reason.replace(f'--param {default.name}: ', '')} "
                            f"(task '{task.name}')", description.source or description.name,
                            default.line, default.column) from None
    return task


def bind(task, params: Mapping[str, Any] | Iterable[str] | None = None, arm: Any = None):
    """``task`` compiled with ``params`` on top of the robot file's defaults (``arm``: a shipped robot's name,
    a robot file or a description; None: no robot file's defaults)."""
    from skilldsl.compiler.tree import compile_task
    from skilldsl.lang.loader import apply_overrides

    params = overrides_of(params)
    if arm is not None:
        task = with_robot_defaults(task, arm, keep=set(params))
    text = {name: value for name, value in params.items() if isinstance(value, str)}
    typed = {name: value for name, value in params.items() if not isinstance(value, str)}
    if text:
        task = apply_overrides(task, text)
    return compile_task(task, params=typed)
