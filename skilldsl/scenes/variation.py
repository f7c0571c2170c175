"""A scene's variants: its objects moved about the table as a person would move them between runs.

A scene file's ``variation`` says, per object, how far it may move (``xy: [dx, dy]``: +-dx, +-dy [m]) and turn
(``yaw_deg``) from where the scene puts it; :func:`varied` draws one variant from a seed (uniformly, the objects
in the scene's order), so that teaching (``skilldsl demos generate``) and evaluation (the ``scenes`` campaign)
each draw their own variants of one scene, from seeds of their own.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class ObjectVariation:
    """How far an object may move [m] along the base x and y axes and turn [deg] about the vertical."""

    dx: float = 0.0
    dy: float = 0.0
    yaw_deg: float = 0.0

    def to_dict(self) -> dict:
        return {"xy": [self.dx, self.dy], "yaw_deg": self.yaw_deg}

    @classmethod
    def from_dict(cls, data: dict) -> ObjectVariation:
        dx, dy = (float(v) for v in data.get("xy", (0.0, 0.0)))
        return cls(dx, dy, float(data.get("yaw_deg", 0.0)))


def varied(spec, seed: int, particles: int | None = None):
    """The variant of :class:`~skilldsl.scenes.spec.SceneSpec` ``spec`` its ``variation`` draws from ``seed``
    (named ``<name>-<seed>``); ``particles`` replaces the particle count of the containers that hold some."""
    rng = np.random.default_rng([seed, 11])
    objects = []
    for item in spec.objects:
        move = spec.variation.get(item.name, ObjectVariation())
        shift = rng.uniform(-1.0, 1.0, 3) * [move.dx, move.dy, move.yaw_deg]
        changes = {"xy": (item.xy[0] + shift[0], item.xy[1] + shift[1]), "yaw_deg": item.yaw_deg + shift[2]}
        if particles is not None and item.particles:
            changes["particles"] = particles
        objects.append(dataclasses.replace(item, **changes))
    return dataclasses.replace(spec, name=f"{spec.name}-{seed}", objects=tuple(objects))
