"""The POUR_DRINK scenes of the comparative study: its four scenarios (scene files in ``tasks/scenes``) and
the random-scene generator, which draws new scene data of the same layout.

The study's Figure 5 shows four starting configurations of the container and the receiving box; the exact
positions are not given. ``tasks/scenes/scenario1.yaml``..``scenario4.yaml`` are our stand-ins, chosen to span
the cell the same way: container left/right, box near/far. Tags: the container 1, the box 2, the four table
spots 10-13.
"""

from __future__ import annotations

from dataclasses import replace
from functools import cache

import numpy as np

from skilldsl.scenes.spec import ObjectSpec, SceneSpec, SpotSpec

CONTAINER_MARKER = 1
BOX_MARKER = 2
GLASS_MARKER = 3
SPOT_MARKERS = (10, 11, 12, 13)
SPOT_XY = ((0.25, 0.33), (0.25, -0.33), (0.55, 0.33), (0.55, -0.33))
DEFAULT_PARTICLES = 24
STUDY_SCENARIOS = 4


def pour_scene(name: str, cup_xy, box_xy, cup_yaw_deg: float = 0.0, box_yaw_deg: float = 0.0,
               particles: int = DEFAULT_PARTICLES, kind: str = "cup") -> SceneSpec:
    """The POUR_DRINK cell: a container with particles, the receiving box, and the four table spots."""
    return SceneSpec(name, (
        ObjectSpec("container", kind, tuple(cup_xy), cup_yaw_deg, CONTAINER_MARKER, particles),
        ObjectSpec("drop_box", "box", tuple(box_xy), box_yaw_deg, BOX_MARKER),
    ), tuple(SpotSpec(f"spot{i}", xy, m) for i, (xy, m) in enumerate(zip(SPOT_XY, SPOT_MARKERS, strict=True))))


@cache
def _scenario_file(number: int) -> SceneSpec:
    from skilldsl.scenes.file import load_scene_file
    from skilldsl.shipped import TASKS

    return load_scene_file(TASKS / "scenes" / f"scenario{number}.yaml", checked=False)   # tested


def study_scenarios(particles: int = DEFAULT_PARTICLES) -> list[SceneSpec]:
    """The four starting configurations of container and box, read from their scene files."""
    scenes = [_scenario_file(number) for number in range(1, STUDY_SCENARIOS + 1)]
    if particles == DEFAULT_PARTICLES:
        return scenes
    return [replace(s, objects=tuple(replace(o, particles=particles) if o.particles else o for o in s.objects))
            for s in scenes]


def random_scene(seed: int, particles: int = DEFAULT_PARTICLES, min_separation: float = 0.24) -> SceneSpec:
    """A POUR_DRINK scene with container and box drawn uniformly in the reachable part of the table."""
    rng = np.random.default_rng([seed, 7])
    low, high = np.array([0.30, -0.22]), np.array([0.48, 0.22])
    while True:
        cup = tuple(round(float(v), 4) for v in rng.uniform(low, high))
        box = tuple(round(float(v), 4) for v in rng.uniform(low, high))
        if np.hypot(cup[0] - box[0], cup[1] - box[1]) >= min_separation:
            break
    cup_yaw, box_yaw = round(float(rng.uniform(-25.0, 25.0)), 2), round(float(rng.uniform(-30.0, 30.0)), 2)
    return pour_scene(f"random{seed}", cup, box, cup_yaw, box_yaw, particles)
