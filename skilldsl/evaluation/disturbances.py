"""Scripted disturbances of a POUR_DRINK episode: what a person in the cell does to the robot's plans.

The task campaign's *disturbed* scene set runs each random scene with one of these, to measure what the
robust task's fallbacks are for (the study's plain sequence failed on exactly such events):

- ``occlusion``: something (a hand) covers the wrist camera from ``at`` for ``duration`` seconds of robot
  time: its images are black and read the near clipping distance, so no tag is seen;
- ``move``: at robot time ``at`` a person puts the container elsewhere, ``offset`` [m] away in the table
  plane (the container and the particles in it are moved together, upright; a held container is left
  alone). Offsets of 8-15 cm make PICK, whose goal was read before, close beside the container;
- ``slip``: at robot time ``at``, or as soon after as the container is held, it turns ``angle`` degrees
  between the finger pads, about the line through them (a bump against the hand). Not drawn for the
  campaigns' disturbed scenes; tests use it for the robust task's re-grasp of a container held tilted.
- ``shift``: at robot time ``at``, or as soon after as the container is held, it slides ``offset`` [m] (x, y in
  the table plane, less its part along the line through the pads) along the finger pads: held off its centre.
  Not drawn either; tests use it for the robust task's re-grasp of an off-centre container.

A disturbance acts on the simulated world and the camera, never on the control code: the robot learns of
it only through its sensors. Each is drawn from a seed, so an episode stays a pure function of its spec.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from skilldsl.sim.cell import move_object, shift_held, turn_held
from skilldsl.sim.scene import SceneSpec

KINDS = ("occlusion", "move", "slip", "shift")
#: a move happens while PICK approaches the container, before the fingers reach it [s of robot time]
MOVE_TIME_RANGE = (1.0, 3.0)
MOVE_DISTANCE_RANGE = (0.08, 0.15)
#: how long the camera stays covered from the start of the episode [s]
OCCLUSION_RANGE = (0.5, 2.5)
#: where a moved container may end up: the random scenes' table region, clear of the box [m]
CONTAINER_REGION = ((0.30, -0.22), (0.48, 0.22))
MIN_BOX_DISTANCE = 0.2


@dataclass(frozen=True)
class Disturbance:
    """One scripted event (see the module docstring); times in seconds of robot time."""

    kind: str
    at: float
    duration: float = 0.0
    offset: tuple[float, float] = (0.0, 0.0)
    angle: float = 0.0

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"unknown disturbance {self.kind!r}; known: {', '.join(KINDS)}")
        if self.at < 0 or self.duration < 0:
            raise ValueError("a disturbance's time and duration must be >= 0")

    def to_dict(self) -> dict:
        data = {**asdict(self), "offset": list(self.offset)}
        if self.kind != "slip":
            del data["angle"]     # the drawn kinds' specs (and so their campaigns' identities) stay as they were
        return data

    @classmethod
    def from_dict(cls, data: dict) -> Disturbance:
        return cls(data["kind"], float(data["at"]), float(data.get("duration", 0.0)),
                   tuple(float(v) for v in data.get("offset", (0.0, 0.0))), float(data.get("angle", 0.0)))

    def describe(self) -> str:
        if self.kind == "occlusion":
            return f"camera covered {self.at:.1f}-{self.at + self.duration:.1f} s"
        if self.kind == "slip":
            return f"held container turned {self.angle:g} deg in the fingers at {self.at:.1f} s"
        if self.kind == "shift":
            return f"held container slid {np.hypot(*self.offset) * 100:.1f} cm along the fingers at {self.at:.1f} s"
        return (f"container moved by {np.hypot(*self.offset) * 100:.1f} cm at {self.at:.1f} s "
                f"(dx {self.offset[0] * 100:+.1f}, dy {self.offset[1] * 100:+.1f} cm)")

    def install(self, robot) -> None:
        """Make the disturbance happen during the coming run of ``robot`` (a PyBulletRobot)."""
        if self.kind == "occlusion":
            robot.camera.occlude(self.at, self.at + self.duration)
        elif self.kind in ("slip", "shift"):
            robot.add_step_callback(_Slip(self))
        else:
            robot.add_step_callback(_Move(self))


class _Move:
    """Control-rate callback that moves the container (and its particles) once, at the disturbance's time."""

    def __init__(self, disturbance: Disturbance) -> None:
        self.disturbance, self.done = disturbance, False

    def __call__(self, robot) -> None:
        if self.done or robot.time < self.disturbance.at:
            return
        self.done = True
        move_object(robot, "container", self.disturbance.offset)


class _Slip:
    """Control-rate callback that turns (``slip``) or slides (``shift``) the held container once, at or after
    the disturbance's time."""

    def __init__(self, disturbance: Disturbance) -> None:
        self.disturbance, self.done = disturbance, False

    def __call__(self, robot) -> None:
        if self.done or robot.time < self.disturbance.at:
            return
        if self.disturbance.kind == "slip":
            self.done = turn_held(robot, self.disturbance.angle)
        else:
            self.done = shift_held(robot, self.disturbance.offset)


def random_disturbance(scene: SceneSpec, seed: int) -> Disturbance:
    """A disturbance for ``scene`` drawn from ``seed``: occlusion or move with equal odds; a move keeps the
    container in the scenes' table region and at least 20 cm from the box."""
    rng = np.random.default_rng([seed, 11])
    if rng.uniform() < 0.5:
        return Disturbance("occlusion", 0.0, round(float(rng.uniform(*OCCLUSION_RANGE)), 2))
    objects = {o.name: o for o in scene.objects}
    cup, box = np.asarray(objects["container"].xy), np.asarray(objects["drop_box"].xy)
    low, high = np.asarray(CONTAINER_REGION[0]), np.asarray(CONTAINER_REGION[1])
    at = round(float(rng.uniform(*MOVE_TIME_RANGE)), 2)
    for _ in range(1000):
        angle = rng.uniform(0.0, 2.0 * np.pi)
        offset = rng.uniform(*MOVE_DISTANCE_RANGE) * np.array([np.cos(angle), np.sin(angle)])
        moved = cup + offset
        if np.all(moved >= low) and np.all(moved <= high) and np.hypot(*(moved - box)) >= MIN_BOX_DISTANCE:
            return Disturbance("move", at, 0.0, tuple(round(float(v), 4) for v in offset))
    raise ValueError(f"scene {scene.name}: no room to move the container")
