"""The task campaign's disturbances: what a person in the POUR_DRINK cell does to the robot's plans, drawn per
scene.

The campaign's *disturbed* scene set runs each random scene with one disturbance of the declared kinds
(:mod:`skilldsl.scenes.disturbances`), to measure what the robust task's fallbacks are for (the study's plain
sequence failed on exactly such events):

- ``occlusion``: something (a hand) covers the wrist camera from the start for 0.5-2.5 s of robot time;
- ``move``: while PICK approaches the container (1-3 s), a person puts it 8-15 cm away in the table plane,
  clear of the box: PICK, whose goal was read before, closes beside it.

Each is drawn from the scene's seed (:func:`random_disturbance`), so an episode stays a pure function of its
spec. The campaign's specs keep the form they were published with (:func:`spec_entry`: ``kind``, ``at``,
``duration``, ``offset``, the container implied), so their resume digests hold; :func:`declared` reads either
form back.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from skilldsl.scenes.disturbances import Disturbance, Move, Occlusion, Slip, parse_disturbance
from skilldsl.scenes.spec import SceneSpec

#: the object a spec's ``move`` moves
CONTAINER = "container"
#: a move happens while PICK approaches the container, before the fingers reach it [s of robot time]
MOVE_TIME_RANGE = (1.0, 3.0)
MOVE_DISTANCE_RANGE = (0.08, 0.15)
#: how long the camera stays covered from the start of the episode [s]
OCCLUSION_RANGE = (0.5, 2.5)
#: where a moved container may end up: the random scenes' table region, clear of the box [m]
CONTAINER_REGION = ((0.30, -0.22), (0.48, 0.22))
MIN_BOX_DISTANCE = 0.2


def random_disturbance(scene: SceneSpec, seed: int) -> Disturbance:
    """A disturbance for ``scene`` drawn from ``seed``: occlusion or move with equal odds; a move keeps the
    container in the scenes' table region and at least 20 cm from the box."""
    rng = np.random.default_rng([seed, 11])
    if rng.uniform() < 0.5:
        return Occlusion(0.0, round(float(rng.uniform(*OCCLUSION_RANGE)), 2))
    objects = {o.name: o for o in scene.objects}
    cup, box = np.asarray(objects[CONTAINER].xy), np.asarray(objects["drop_box"].xy)
    low, high = np.asarray(CONTAINER_REGION[0]), np.asarray(CONTAINER_REGION[1])
    at = round(float(rng.uniform(*MOVE_TIME_RANGE)), 2)
    for _ in range(1000):
        angle = rng.uniform(0.0, 2.0 * np.pi)
        offset = rng.uniform(*MOVE_DISTANCE_RANGE) * np.array([np.cos(angle), np.sin(angle)])
        moved = cup + offset
        if np.all(moved >= low) and np.all(moved <= high) and np.hypot(*(moved - box)) >= MIN_BOX_DISTANCE:
            return Move(at, CONTAINER, tuple(round(float(v), 4) for v in offset))
    raise ValueError(f"scene {scene.name}: no room to move the container")


def spec_entry(disturbance: Disturbance) -> dict[str, Any]:
    """``disturbance`` in the form the task campaign's specs hold (see the module docstring)."""
    duration = getattr(disturbance, "duration", 0.0)
    entry = {"kind": disturbance.kind, "at": disturbance.at, "duration": duration,
             "offset": list(getattr(disturbance, "offset", (0.0, 0.0)))}
    if isinstance(disturbance, Slip):
        entry["angle"] = disturbance.angle
    return entry


def declared(entry: Mapping[str, Any] | Disturbance) -> Disturbance:
    """The declared disturbance of a spec entry (:func:`spec_entry`'s form, or any form
    :func:`~skilldsl.scenes.disturbances.parse_disturbance` reads)."""
    if isinstance(entry, Disturbance) or "object" in entry or "duration" not in entry and "offset" not in entry:
        return parse_disturbance(entry)
    kind = entry["kind"]
    if kind == "move":
        return Move(float(entry["at"]), CONTAINER, tuple(float(v) for v in entry["offset"]))
    if kind == "slip":
        return Slip(float(entry["at"]), float(entry["angle"]))
    return parse_disturbance({"kind": kind, "at": entry["at"], "duration": entry["duration"]})
