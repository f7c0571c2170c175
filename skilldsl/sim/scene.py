"""Scene descriptions of the cell: which objects stand where, and which ArUco tag marks each object or spot.

A :class:`SceneSpec` is plain data (it round-trips through :meth:`SceneSpec.to_dict` / :meth:`from_dict`, so
scenes can live in YAML or JSON); :func:`build_scene` creates it in a :class:`~skilldsl.sim.world.World`.
Positions are in the robot base frame [m], on the table plane (z = 0); yaws in degrees.

Tags (DICT_6X6_50, 30 mm black square, see :mod:`skilldsl.sim.markers`) lie flat, face up, on each object's
tag tab at the rim (containers, box) or on the table (spots). The tag frame is ``object_pose * tag_pose``
with ``tag_pose`` the object's :attr:`~skilldsl.sim.objects.SimObject.tag_pose` (also in
``Scene.tag_in_object``), so a task can go from a perceived tag to the object (:func:`object_from_tag`).
Containers (cup, bottle, glass) carry the tab on their -x side at the rim, 5.4 cm (cup) from the axis,
top face at rim height; the box carries it outside its -x wall at the rim, centre 10.5 cm from the box
centre.

The four scenarios of the comparative study (its Figure 5 shows four starting configurations of the
container and the receiving box; the exact positions are not given) are :func:`study_scenarios`, chosen to
span the cell the same way: container left/right, box near/far. :func:`random_scene` draws new ones.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

import numpy as np
from scipy.spatial.transform import Rotation

from skilldsl.geometry import Pose
from skilldsl.sim.objects import CONTAINER_SHAPES, ParticleSpec, SimObject, fill_particles, make_box, make_container
from skilldsl.sim.world import World

#: Tag ids used by the standard scenes.
CONTAINER_MARKER = 1
BOX_MARKER = 2
GLASS_MARKER = 3
SPOT_MARKERS = (10, 11, 12, 13)
MARKER_SIZE_M = 0.030
DEFAULT_PARTICLES = 24
#: bounds of a scene file's sizes: building more takes minutes and gigabytes (each particle is a body)
MAX_PARTICLES = 1000
MAX_SCENE_ENTRIES = 100
#: A TCP pose from which the wrist camera sees the tags of every standard and random scene (checked on the
#: four scenarios and random scenes 0-19): 46 cm above the table over its middle, pointing down, turned
#: 90 deg so that the image's long side spans the table's width. The arm's home pose is this pose.
LOOK_POSE = Pose([0.36, 0.0, 0.46], [1.0, 0.0, 0.0, 0.0]).rotated([0.0, 0.0, 1.0], np.pi / 2, frame="world")


@dataclass(frozen=True)
class ObjectSpec:
    """An object: ``kind`` is cup, bottle, glass or box; ``xy`` [m]; ``yaw_deg``; its tag id (None: no tag);
    ``particles`` the number of spheres inside (containers only)."""

    name: str
    kind: str
    xy: tuple[float, float]
    yaw_deg: float = 0.0
    marker_id: int | None = None
    particles: int = 0

    def pose(self) -> Pose:
        return Pose([self.xy[0], self.xy[1], 0.0], Rotation.from_euler("z", self.yaw_deg, degrees=True).as_quat())


@dataclass(frozen=True)
class SpotSpec:
    """A tag fixed on the table at ``xy`` [m] with ``yaw_deg``: a place to put things."""

    name: str
    xy: tuple[float, float]
    marker_id: int
    yaw_deg: float = 0.0

    def pose(self) -> Pose:
        return ObjectSpec(self.name, "spot", self.xy, self.yaw_deg).pose()


@dataclass(frozen=True)
class SceneSpec:
    """Objects and spots of a scene."""

    name: str = "empty"
    objects: tuple[ObjectSpec, ...] = ()
    spots: tuple[SpotSpec, ...] = ()
    marker_size_m: float = MARKER_SIZE_M

    def to_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def from_dict(cls, data: dict) -> SceneSpec:
        known = {"name", "objects", "spots", "marker_size_m"}
        unknown = set(data) - known
        if unknown:
            raise ValueError(f"unknown scene keys {sorted(unknown)} (known: {sorted(known)})")
        objects = tuple(ObjectSpec(**{**o, "xy": _table_point(o.get("xy"), o.get("name"))})
                        for o in data.get("objects", ()))
        spots = tuple(SpotSpec(**{**s, "xy": _table_point(s.get("xy"), s.get("name"))}) for s in data.get("spots", ()))
        if len(objects) + len(spots) > MAX_SCENE_ENTRIES:
            raise ValueError(f"{len(objects) + len(spots)} objects and spots, more than {MAX_SCENE_ENTRIES}")
        for o in objects:
            if not isinstance(o.particles, int) or not 0 <= o.particles <= MAX_PARTICLES:
                raise ValueError(f"{o.name!r}: particles must be a whole number from 0 to {MAX_PARTICLES}, "
                                 f"not {o.particles!r}")
        return cls(data.get("name", "scene"), objects, spots, float(data.get("marker_size_m", MARKER_SIZE_M)))

    def marker_ids(self) -> dict[str, int]:
        """Tag id of every tagged object and spot, by name."""
        ids = {o.name: o.marker_id for o in self.objects if o.marker_id is not None}
        ids.update({s.name: s.marker_id for s in self.spots})
        return ids


def _table_point(value, name) -> tuple[float, float]:
    """``xy`` of a scene entry as two finite numbers [m] (ValueError naming the entry otherwise)."""
    try:
        x, y = (float(v) for v in value)
    except (TypeError, ValueError):
        raise ValueError(f"{name!r}: xy must be two numbers [m], not {value!r}") from None
    if not (np.isfinite(x) and np.isfinite(y)):
        raise ValueError(f"{name!r}: xy must be finite, not {value!r}")
    return x, y


@dataclass
class Scene:
    """A scene built in a world: its objects by name and the tag handles by id."""

    spec: SceneSpec
    objects: dict[str, SimObject] = field(default_factory=dict)
    markers: dict = field(default_factory=dict)       # marker id -> skilldsl.sim.markers.MarkerHandle
    tag_in_object: dict[int, Pose] = field(default_factory=dict)

    def marker_sizes(self) -> dict[int, float]:
        return {marker_id: self.spec.marker_size_m for marker_id in self.markers}

    def particles(self) -> list[int]:
        return [b for o in self.objects.values() for b in o.particles]


def object_from_tag(tag_pose: Pose, tag_in_object: Pose) -> Pose:
    """Object frame (bottom centre) from a perceived tag pose and the tag's pose in the object frame."""
    return tag_pose * tag_in_object.inverse()


def build_scene(world: World, spec: SceneSpec, rng: np.random.Generator | None = None,
                particle: ParticleSpec | None = None) -> Scene:
    """Create ``spec``'s objects, particles and tags in ``world``."""
    from skilldsl.sim import markers

    scene = Scene(spec)
    for o in spec.objects:
        if o.name in scene.objects:
            raise ValueError(f"scene {spec.name!r} has two objects called {o.name!r}")
        if o.kind == "box":
            obj = make_box(world, o.name, o.pose())
        elif o.kind in CONTAINER_SHAPES:
            obj = make_container(world, o.name, o.kind, o.pose())
            obj.particles = fill_particles(world, obj, o.particles, particle)
        else:
            raise ValueError(f"unknown object kind {o.kind!r} (cup, bottle, glass, box)")
        scene.objects[o.name] = obj
        if o.marker_id is not None and obj.tag_pose is not None:
            _check_new_marker(scene, o.marker_id)
            scene.markers[o.marker_id] = markers.attach_marker(world.client, obj.body, o.marker_id,
                                                               spec.marker_size_m, obj.tag_pose)
            scene.tag_in_object[o.marker_id] = scene.markers[o.marker_id].local_pose   # includes the quad's lift
    for s in spec.spots:
        _check_new_marker(scene, s.marker_id)
        scene.markers[s.marker_id] = markers.add_fixed_marker(world.client, s.marker_id, spec.marker_size_m,
                                                              s.pose())
        scene.tag_in_object[s.marker_id] = s.pose().inverse() * scene.markers[s.marker_id].local_pose
    return scene


def _check_new_marker(scene: Scene, marker_id: int) -> None:
    if marker_id in scene.markers:
        raise ValueError(f"scene {scene.spec.name!r} uses tag {marker_id} twice")


def pour_scene(name: str, cup_xy, box_xy, cup_yaw_deg: float = 0.0, box_yaw_deg: float = 0.0,
               particles: int = DEFAULT_PARTICLES, kind: str = "cup") -> SceneSpec:
    """The POUR_DRINK cell: a container with particles, the receiving box, and the four table spots."""
    return SceneSpec(name, (
        ObjectSpec("container", kind, tuple(cup_xy), cup_yaw_deg, CONTAINER_MARKER, particles),
        ObjectSpec("drop_box", "box", tuple(box_xy), box_yaw_deg, BOX_MARKER),
    ), tuple(SpotSpec(f"spot{i}", xy, m) for i, (xy, m) in enumerate(zip(
        ((0.25, 0.33), (0.25, -0.33), (0.55, 0.33), (0.55, -0.33)), SPOT_MARKERS, strict=True))))


def study_scenarios(particles: int = DEFAULT_PARTICLES) -> list[SceneSpec]:
    """The four starting configurations of container and box (our stand-ins for the study's Figure 5)."""
    return [
        pour_scene("scenario1", (0.34, 0.16), (0.42, -0.14), particles=particles),
        pour_scene("scenario2", (0.40, -0.17), (0.36, 0.15), particles=particles),
        pour_scene("scenario3", (0.30, 0.05), (0.50, -0.02), box_yaw_deg=90.0, particles=particles),
        pour_scene("scenario4", (0.46, 0.14), (0.32, -0.18), cup_yaw_deg=20.0, box_yaw_deg=-20.0,
                   particles=particles),
    ]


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


def load_scene(scene) -> SceneSpec:
    """A :class:`SceneSpec` from a spec, a dict, ``"empty"``, ``"scenario1"``..``"scenario4"``,
    ``"random<seed>"`` (e.g. ``"random12"``), or the path of a YAML/JSON file holding :meth:`SceneSpec.to_dict`."""
    if scene is None:
        return SceneSpec()
    if isinstance(scene, SceneSpec):
        return scene
    if isinstance(scene, dict):
        return SceneSpec.from_dict(scene)
    text = str(scene)
    if text == "empty":
        return SceneSpec()
    if text.startswith("scenario") and text[8:].isdigit() and 1 <= int(text[8:]) <= 4:
        return study_scenarios()[int(text[8:]) - 1]
    if text.startswith("random") and text[6:].isdigit():
        return random_scene(int(text[6:]))
    from pathlib import Path

    from skilldsl.inputs import load_yaml_file

    path = Path(text)
    if not path.is_file():
        raise ValueError(f"unknown scene {text!r}: not scenario1..4, random<seed>, empty, or a scene file")
    data = load_yaml_file(path)     # JSON is YAML
    if not isinstance(data, dict):
        raise ValueError(f"{path}: a scene file holds a mapping (name, objects, spots)")
    return SceneSpec.from_dict(data)


#: Default cells by task-name prefix, for ``skilldsl run`` without ``--scene`` (see :func:`default_scene`).
_DEFAULT_SCENES: dict[str, object] = {"pour": lambda: study_scenarios()[0]}


def register_default_scene(name_prefix: str, factory) -> None:
    """Make ``factory()`` (returning a :class:`SceneSpec`) the default cell of tasks named ``name_prefix...``."""
    _DEFAULT_SCENES[name_prefix] = factory


def default_scene(task) -> SceneSpec:
    """The cell a task is written for, by its name (``pour_drink*``: the study's scenario 1); else empty.

    The longest registered prefix of ``task.name`` (or of ``task`` itself when it is a string) wins.
    """
    name = str(getattr(task, "name", task) or "")
    matches = [prefix for prefix in _DEFAULT_SCENES if name.startswith(prefix)]
    if not matches:
        return SceneSpec()
    return _DEFAULT_SCENES[max(matches, key=len)]()
