"""Disturbances: a person pushing the tool with a force for a while, replayable from tests and the CLI.

``Disturbance(at, duration, force)``: from robot time ``at`` [s], for ``duration`` [s], a force ``force``
(3,) [N] in the base frame acts on the wiper (a hand pulling it; a saturated point-to-point constraint
towards a point far along the force, re-aimed every control step, so the pull has exactly the given size
and direction). The wrist F/T sensor measures it like any external force. A stiff position-controlled
skill resists it; the compliant wiping controller yields to it (see :mod:`skilldsl.wiping.force`).

The command-line form is ``--disturb at=4.0,duration=1.5,force=30`` (a horizontal push of 30 N along
+y), ``force=0,30,0`` (a vector) or ``force=30,direction=90`` (30 N at 90 deg from +x in the table plane).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from skilldsl.errors import UserError

#: how far [m] ahead of the tool the pulling point is kept (the constraint then always saturates)
_REACH = 0.5


@dataclass(frozen=True)
class Disturbance:
    """A push of ``force`` (3,) [N] on the tool from time ``at`` [s] for ``duration`` [s]."""

    at: float
    duration: float
    force: tuple[float, float, float]

    def __post_init__(self) -> None:
        if not (np.isfinite(self.at) and self.at >= 0):
            raise ValueError(f"disturbance time must be >= 0, got {self.at}")
        if not (np.isfinite(self.duration) and self.duration > 0):
            raise ValueError(f"disturbance duration must be positive, got {self.duration}")
        if len(self.force) != 3 or not np.all(np.isfinite(self.force)):
            raise ValueError(f"disturbance force must be three finite numbers, got {self.force}")

    @property
    def end(self) -> float:
        return self.at + self.duration

    def active(self, time: float) -> bool:
        return self.at <= time < self.end

    def to_dict(self) -> dict:
        return {"at": self.at, "duration": self.duration, "force": list(self.force)}


def parse_disturbance(text: str) -> Disturbance:
    """A :class:`Disturbance` from ``at=4.0,duration=1.5,force=30[,direction=deg]`` or ``force=fx,fy,fz``.

    Raises :class:`~skilldsl.errors.UserError` with what is wrong.
    """
    fields: dict[str, list[str]] = {}
    key = None
    for part in (s.strip() for s in text.split(",")):
        if "=" in part:
            key, value = (s.strip() for s in part.split("=", 1))
            if key in fields:
                raise UserError(f"--disturb: '{key}' given twice in {text!r}")
            fields[key] = [value]
        elif key is not None and part:
            fields[key].append(part)
        else:
            raise UserError(f"--disturb: expected key=value items, got {text!r}")
    unknown = set(fields) - {"at", "duration", "force", "direction"}
    if unknown:
        raise UserError(f"--disturb: unknown key(s) {sorted(unknown)} (use at, duration, force, direction)")
    missing = {"at", "duration", "force"} - set(fields)
    if missing:
        raise UserError(f"--disturb: missing {sorted(missing)} in {text!r} (e.g. at=4.0,duration=1.5,force=30)")
    try:
        numbers = {k: [float(v) for v in values] for k, values in fields.items()}
    except ValueError:
        raise UserError(f"--disturb: not a number in {text!r}") from None
    for k in ("at", "duration", "direction"):
        if k in numbers and len(numbers[k]) != 1:
            raise UserError(f"--disturb: '{k}' takes one number")
    force = numbers["force"]
    if len(force) == 1:
        angle = np.radians(numbers.get("direction", [90.0])[0])
        force = [force[0] * np.cos(angle), force[0] * np.sin(angle), 0.0]
    elif len(force) != 3 or "direction" in numbers:
        raise UserError("--disturb: force is one number (with an optional direction) or three (fx,fy,fz)")
    try:
        return Disturbance(numbers["at"][0], numbers["duration"][0], tuple(float(f) for f in force))
    except ValueError as error:
        raise UserError(f"--disturb: {error}") from None


class DisturbanceInjector:
    """Applies ``disturbances`` to ``body`` (the wiper) of a PyBullet robot; call :meth:`attach` once.

    Times are counted from :meth:`attach` (the start of the run); ``log`` keeps (start, end) of the pushes
    that actually happened, on that clock.
    """

    def __init__(self, robot, body: int, disturbances: list[Disturbance] | tuple = ()) -> None:
        from skilldsl.sim.cell import Pull

        self.robot, self.body = robot, body
        self.pull = Pull(robot.world, body, _REACH)
        self.disturbances = sorted(disturbances, key=lambda d: d.at)
        self._active: Disturbance | None = None
        self.log: list[tuple[float, float]] = []
        self.time_origin = 0.0

    def attach(self) -> DisturbanceInjector:
        self.time_origin = self.robot.time
        self.robot.add_step_callback(self._step)
        return self

    def _step(self, robot) -> None:
        now = robot.time - self.time_origin
        current = next((d for d in self.disturbances if d.active(now)), None)
        if current is not self._active:
            self.pull.release()
            self._active = current
            if current is not None:
                self.log.append((now, current.end))
        if current is not None:
            self.pull.apply(current.force)
