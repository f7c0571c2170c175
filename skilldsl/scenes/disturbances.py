"""Disturbances: what a person in the cell does during a run, declared as data (one list, one parser).

A run's disturbances come from its scene (``disturbances:`` in a scene file), the command line
(``skilldsl run --disturb``) and campaign specs; all of them are read by :func:`parse_disturbance`, checked
against one table (:data:`KINDS`), and applied by the simulated cell (:mod:`skilldsl.sim.disturbances`). They
act on the world and the camera, never on the control code: the robot learns of them only through its
sensors. Times are seconds of robot time from the start of the run.

======== ====================================================================== ===========================
kind     what happens                                                           fields
======== ====================================================================== ===========================
push     a hand pushes the end effector (the tool welded to the flange, if the   ``at``, ``duration``,
         scene has one) with a constant force                                   ``force``, ``direction``
move     a person puts an object elsewhere, upright and at rest (not while it   ``at``, ``object``,
         is held)                                                               ``offset``
occlusion something covers the wrist camera: its images are black, no tag is    ``at``, ``duration``
         seen
slip     the held object turns between the finger pads (a bump against the      ``at``, ``angle``
         hand), at ``at`` or as soon after as something is held
======== ====================================================================== ===========================

``force`` is three numbers (fx, fy, fz) [N] in the base frame, or one number: a horizontal push of that size
at ``direction`` degrees from +x (default 90: along +y). ``offset`` is (dx, dy) [m] in the table plane,
``angle`` degrees. A disturbance without a ``kind`` is a push.

The text form of the command line is ``[KIND:]key=value,...`` with lists continued after commas::

    at=4,duration=1.5,force=30                  # a push of 30 N along +y
    push:at=4,duration=1.5,force=0,30,0
    move:at=2,object=container,offset=0.1,0
    occlusion:at=0,duration=2
    slip:at=9,angle=25

Every problem is a :class:`DisturbanceError` naming the field; the callers say where the disturbance was
written (``--disturb 'at=x': at: ...``, ``scene.yaml:12:9: error: disturbances[0].at: ...``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, fields
from typing import Any

from skilldsl.errors import UserError
from skilldsl.hyperparameters import Param, is_kind

#: the push of a disturbance without a kind, at this angle [deg] from +x when only its size is given
DEFAULT_DIRECTION_DEG = 90.0


class DisturbanceError(UserError):
    """A disturbance that cannot be applied: ``field`` (None: the whole entry) and what is wrong with it."""

    def __init__(self, field: str | None, message: str):
        super().__init__(f"{field}: {message}" if field else message)
        self.field, self.reason = field, message


@dataclass(frozen=True)
class Disturbance:
    """One disturbance (see the module docstring); ``kind`` names it, ``at`` [s] is when it starts."""

    at: float

    kind = ""

    def to_dict(self) -> dict[str, Any]:
        data = {"kind": self.kind}
        for f in fields(self):
            value = getattr(self, f.name)
            data[f.name] = list(value) if isinstance(value, tuple) else value
        return data

    def describe(self) -> str:
        raise NotImplementedError


@dataclass(frozen=True)
class Push(Disturbance):
    """A force ``force`` (3,) [N], base frame, on the end effector from ``at`` for ``duration`` [s]."""

    duration: float
    force: tuple[float, float, float]

    kind = "push"

    @property
    def end(self) -> float:
        return self.at + self.duration

    def describe(self) -> str:
        size = math.hypot(*self.force)
        return f"pushed with {size:.0f} N {self.at:.1f}-{self.end:.1f} s"


@dataclass(frozen=True)
class Move(Disturbance):
    """Object ``object`` put ``offset`` (dx, dy) [m] away at ``at``."""

    object: str
    offset: tuple[float, float]

    kind = "move"

    def describe(self) -> str:
        dx, dy = self.offset
        return (f"{self.object} moved by {math.hypot(dx, dy) * 100:.1f} cm at {self.at:.1f} s "
                f"(dx {dx * 100:+.1f}, dy {dy * 100:+.1f} cm)")


@dataclass(frozen=True)
class Occlusion(Disturbance):
    """The wrist camera covered from ``at`` for ``duration`` [s]."""

    duration: float

    kind = "occlusion"

    def describe(self) -> str:
        return f"camera covered {self.at:.1f}-{self.at + self.duration:.1f} s"


@dataclass(frozen=True)
class Slip(Disturbance):
    """The held object turned ``angle`` degrees between the finger pads at ``at`` (or when next held)."""

    angle: float

    kind = "slip"

    def describe(self) -> str:
        return f"held object turned {self.angle:g} deg in the fingers at {self.at:.1f} s"


@dataclass(frozen=True)
class DisturbanceKind:
    """A kind of disturbance: its record and the fields it is written with (:class:`Param` each; a field
    without a default is required)."""

    name: str
    record: type[Disturbance]
    fields: tuple[Param, ...]
    doc: str


_AT = Param("at", ("float",), low=0.0)
_DURATION = Param("duration", ("float",), low=0.0, open_low=True)

#: every kind of disturbance, by name: the one table the parser, ``skilldsl check`` and docs/scenes.md read
KINDS: dict[str, DisturbanceKind] = {kind.name: kind for kind in (
    DisturbanceKind("push", Push, (_AT, _DURATION, Param("force", ("float", "list")),
                                   Param("direction", ("float",), default=DEFAULT_DIRECTION_DEG)),
                    "a hand pushes the end effector"),
    DisturbanceKind("move", Move, (_AT, Param("object", ("str",)), Param("offset", ("list",))),
                    "an object is put elsewhere"),
    DisturbanceKind("occlusion", Occlusion, (_AT, _DURATION), "the wrist camera is covered"),
    DisturbanceKind("slip", Slip, (_AT, Param("angle", ("float",))), "the held object turns in the fingers"),
)}


def parse_disturbance(value: str | Mapping[str, Any] | Disturbance) -> Disturbance:
    """The :class:`Disturbance` that ``value`` declares: a mapping (scene files, campaign specs), the command
    line's text form, or a disturbance (returned as it is). Raises :class:`DisturbanceError`."""
    if isinstance(value, Disturbance):
        return value
    if isinstance(value, str):
        value = _read_text(value)
    if not isinstance(value, Mapping):
        raise DisturbanceError(None, f"a disturbance is a mapping of its fields, got {value!r}")
    entry = dict(value)
    name = entry.pop("kind", "push")
    kind = KINDS.get(name) if isinstance(name, str) else None
    if kind is None:
        raise DisturbanceError("kind", f"unknown disturbance {name!r} (known: {', '.join(KINDS)})")
    declared = {param.name: param for param in kind.fields}
    unknown = sorted(str(key) for key in entry if key not in declared)
    if unknown:
        raise DisturbanceError(unknown[0], f"not a field of a {kind.name} (its fields: {', '.join(declared)})")
    values = {}
    for param in kind.fields:
        if param.name not in entry:
            if param.default is None:
                raise DisturbanceError(param.name, f"missing (a {kind.name} needs {', '.join(_required(kind))})")
            values[param.name] = param.default
            continue
        values[param.name] = _checked(param, entry[param.name])
    return _record(kind, values)


def _required(kind: DisturbanceKind) -> list[str]:
    return [param.name for param in kind.fields if param.default is None]


def _checked(param: Param, value: Any) -> Any:
    if not any(is_kind(value, k) for k in param.kinds):
        raise DisturbanceError(param.name, f"expected {param.describe()}, got {value!r}")
    if is_kind(value, "list"):
        if not all(is_kind(v, "float") and math.isfinite(v) for v in value):
            raise DisturbanceError(param.name, f"expected finite numbers, got {list(value)!r}")
        return tuple(float(v) for v in value)
    if is_kind(value, "float"):
        if not param.within(value):
            raise DisturbanceError(param.name, f"expected {param.describe()}, got {value!r}")
        return float(value)
    return value


def _record(kind: DisturbanceKind, values: dict[str, Any]) -> Disturbance:
    if kind.record is Push:
        force, direction = values.pop("force"), values.pop("direction")
        if isinstance(force, float):
            angle = math.radians(direction)
            force = (force * math.cos(angle), force * math.sin(angle), 0.0)
        elif len(force) != 3:
            raise DisturbanceError("force", f"one number (with a direction) or three (fx, fy, fz), got {list(force)}")
        values["force"] = tuple(force)
    if kind.record is Move and len(values["offset"]) != 2:
        raise DisturbanceError("offset", f"two numbers (dx, dy) [m], got {list(values['offset'])}")
    return kind.record(**values)


def _read_text(text: str) -> dict[str, Any]:
    """``[KIND:]key=value,...`` (see the module docstring) as a mapping of numbers, lists and names."""
    body = text.strip()
    head, colon, rest = body.partition(":")
    entry: dict[str, Any] = {}
    if colon and "=" not in head:
        entry["kind"], body = head.strip(), rest
    raw: dict[str, list[str]] = {}
    key = None
    for part in (s.strip() for s in body.split(",")):
        if "=" in part:
            key, item = (s.strip() for s in part.split("=", 1))
            if key in raw or key == "kind" and "kind" in entry:
                raise DisturbanceError(key, "given twice")
            raw[key] = [item]
        elif key is not None and part:
            raw[key].append(part)
        else:
            raise DisturbanceError(None, "expected [KIND:]key=value,... (e.g. at=4,duration=1.5,force=30)")
    for key, items in raw.items():
        entry[key] = _text_value(items)
    return entry


def _text_value(items: list[str]) -> Any:
    numbers = []
    for item in items:
        try:
            numbers.append(float(item))
        except ValueError:
            return items[0] if len(items) == 1 else items
    return numbers[0] if len(numbers) == 1 else numbers


def disturbances_from_cli(texts) -> tuple[Disturbance, ...]:
    """The ``--disturb`` texts as disturbances; a :class:`~skilldsl.errors.UserError` names the bad one."""
    out = []
    for text in texts:
        try:
            out.append(parse_disturbance(text))
        except DisturbanceError as error:
            raise UserError(f"--disturb {text!r}: {error.message}") from None
    return tuple(out)
