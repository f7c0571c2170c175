"""A scene's variants: its objects moved about the table as a person would move them between runs.

A variation says, per object, how far it may move (``xy``: +-dx, +-dy [m]) and turn (``yaw`` [rad]) from where
the scene puts it; :func:`varied` draws one variant from a seed (uniformly, the objects in the scene's order),
so teaching and evaluation can each draw their own variants of one scene with seeds of their own.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from skilldsl.scenes.spec import SceneSpec


@dataclass(frozen=True)
class ObjectVariation:
    """How far an object may move [m] along the base x and y axes and turn [rad] about the vertical."""

    dx: float = 0.0
    dy: float = 0.0
    yaw: float = 0.0


def varied(spec: SceneSpec, variation: dict[str, ObjectVariation], seed: int,
           particles: int | None = None) -> SceneSpec:
    """The variant of ``spec`` drawn from ``seed`` (named ``<name>-<seed>``); ``particles`` replaces the
    particle count of the containers that hold some."""
    rng = np.random.default_rng([seed, 11])
    objects = []
    for item in spec.objects:
        move = variation.get(item.name, ObjectVariation())
        shift = rng.uniform(-1.0, 1.0, 3) * [move.dx, move.dy, np.degrees(move.yaw)]
        changes = {"xy": (item.xy[0] + shift[0], item.xy[1] + shift[1]), "yaw_deg": item.yaw_deg + shift[2]}
        if particles is not None and item.particles:
            changes["particles"] = particles
        objects.append(dataclasses.replace(item, **changes))
    return dataclasses.replace(spec, name=f"{spec.name}-{seed}", objects=tuple(objects))
