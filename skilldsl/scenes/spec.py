"""A scene as plain data: the table, the objects on it, the ArUco tags, the particles, where the arm starts,
its tool, painted patches, scattered parts, and the components that score and disturb a run (docs/scenes.md).

One format for both robots: the PyBullet cell builds bodies from it (:func:`skilldsl.sim.scene.build_scene`),
the kinematic robot places its markers from it (:func:`skilldsl.scenes.kinematic.kinematic_markers`).
:meth:`SceneSpec.to_dict` / :meth:`SceneSpec.from_dict` round-trip it through YAML or JSON;
:func:`skilldsl.scenes.load.load_scene_file` reads a file against ``skilldsl/schema/scene.schema.json`` with
located errors. Positions are in the robot base frame [m], objects stand on the table plane (z = 0), yaws and
angles are in degrees.

An object is one of the cell's built-in kinds (``cup``, ``bottle``, ``glass``: containers with a tag tab at
the rim that can hold particles; ``box``: the fixed receiving box), a primitive (``block`` of ``size``,
``cylinder`` of ``radius`` and ``height``), a ``ring`` (a fixed annulus: a hole of ``radius``, ``outer_radius``,
``height``), or a ``urdf`` / ``mesh`` file. Its tag (``marker_id``) lies where the kind puts it (the tab of a
container or box, the top face of a primitive) unless ``tag`` places it in the object frame; a ring, URDF or
mesh object needs ``tag`` to carry one. The other parts of a scene are in :mod:`skilldsl.scenes.fixtures`,
its disturbances in :mod:`skilldsl.scenes.disturbances`.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field, fields, is_dataclass

from scipy.spatial.transform import Rotation

from skilldsl.files.datafile import pose_from_data
from skilldsl.geometry import Pose
from skilldsl.scenes.disturbances import Disturbance, parse_disturbance
from skilldsl.scenes.fixtures import (
    ComponentSpec,
    ContactSpec,
    PatchSpec,
    PhysicsSpec,
    RegionSpec,
    ScatterSpec,
    StartSpec,
    ToolSpec,
    WeldSpec,
)

MARKER_SIZE_M = 0.030
BUILT_IN_KINDS = ("cup", "bottle", "glass", "box")
PRIMITIVE_KINDS = ("block", "cylinder", "ring")
FILE_KINDS = ("urdf", "mesh")
KINDS = BUILT_IN_KINDS + PRIMITIVE_KINDS + FILE_KINDS
#: Keys of a scene that only the kinematic robot uses (its home pose, grasp radius, workspace box, constant F/T
#: reading); the PyBullet cell refuses them: its arm, workspace and sensor are its own.
KINEMATIC_KEYS = ("home", "grasp_radius", "workspace", "wrench")


@dataclass(frozen=True)
class TagPlacement:
    """Where an object's tag lies in the object frame (z out of the face it lies on), and its size [m]."""

    position: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rpy_deg: tuple[float, float, float] = (0.0, 0.0, 0.0)
    size_m: float | None = None

    def pose(self) -> Pose:
        return pose_from_data({"position": self.position, "rpy_deg": self.rpy_deg})


@dataclass(frozen=True)
class ObjectSpec:
    """An object standing on the table at ``xy`` [m] turned by ``yaw_deg``; see the module docstring.

    ``marker_id`` is its tag (None: no tag); ``particles`` the spheres inside (containers only); ``size``
    [m] of a block, ``radius`` and ``height`` [m] of a cylinder, ``radius`` (of the hole), ``outer_radius``
    and ``height`` of a ring, ``file`` (relative to the scene file) and
    ``scale`` of a URDF or mesh; ``mass`` [kg] (0: fixed in place); ``graspable`` whether the robot can carry
    it (the kinematic robot its tag; the simulated cell holds it once both finger pads touch it; default:
    containers yes, others no); ``color`` RGBA.
    """

    name: str
    kind: str
    xy: tuple[float, float]
    yaw_deg: float = 0.0
    marker_id: int | None = None
    particles: int = 0
    size: tuple[float, float, float] | None = None
    radius: float | None = None
    height: float | None = None
    outer_radius: float | None = None
    file: str | None = None
    scale: float | None = None
    mass: float | None = None
    graspable: bool | None = None
    color: tuple[float, float, float, float] | None = None
    tag: TagPlacement | None = None

    def pose(self) -> Pose:
        return Pose([self.xy[0], self.xy[1], 0.0], Rotation.from_euler("z", self.yaw_deg, degrees=True).as_quat())

    def is_graspable(self) -> bool:
        return self.graspable if self.graspable is not None else self.kind in ("cup", "bottle", "glass")


@dataclass(frozen=True)
class SpotSpec:
    """A tag fixed on the table at ``xy`` [m] with ``yaw_deg``: a place to put things."""

    name: str
    xy: tuple[float, float]
    marker_id: int
    yaw_deg: float = 0.0
    size_m: float | None = None

    def pose(self) -> Pose:
        return ObjectSpec(self.name, "spot", self.xy, self.yaw_deg).pose()


@dataclass(frozen=True)
class MarkerSpec:
    """A tag at a pose of its own in the base frame (``position`` [m], ``rpy_deg`` or a ``quaternion``).

    Both robots show it where it is; ``visible: false`` hides it. ``graspable``, ``width`` and
    ``grasp_point`` (in the tag's axes [m]) are for the kinematic robot, which carries a graspable tag when
    the gripper closes on its grasp point; the PyBullet cell needs an object to grasp and refuses them.
    """

    marker_id: int
    position: tuple[float, float, float]
    rpy_deg: tuple[float, float, float] | None = None
    quaternion: tuple[float, float, float, float] | None = None
    visible: bool = True
    graspable: bool = False
    width: float | None = None
    grasp_point: tuple[float, float, float] | None = None
    size_m: float | None = None

    def pose(self) -> Pose:
        return pose_from_data({"position": self.position, "rpy_deg": self.rpy_deg, "quaternion": self.quaternion})


@dataclass(frozen=True)
class TableSpec:
    """The table: outer ``size`` (x, y, thickness) [m], its top at z = 0, centred at ``center_xy``."""

    size: tuple[float, float, float] = (1.2, 1.5, 0.1)
    center_xy: tuple[float, float] = (0.35, 0.0)


@dataclass(frozen=True)
class ParticleSettings:
    """The spheres poured from containers: ``radius`` [m], ``mass`` [kg] each, ``friction``."""

    radius: float = 0.0065
    mass: float = 0.003
    friction: float = 0.3


@dataclass(frozen=True)
class SceneSpec:
    """The data of a scene: objects, spots, free markers, table, particles, where the arm starts, its tool,
    patches, scattered parts, physics, the run's disturbances and scorer, and kinematic-robot options.

    ``settle_s`` [s]: how long the cell runs, its clock counting, after the tool, patches and parts are added
    and before the task's first tick (parts dropped on the table come to rest)."""

    name: str = "empty"
    objects: tuple[ObjectSpec, ...] = ()
    spots: tuple[SpotSpec, ...] = ()
    marker_size_m: float = MARKER_SIZE_M
    markers: tuple[MarkerSpec, ...] = ()
    table: TableSpec | None = None
    particle: ParticleSettings | None = None
    kinematic: dict = field(default_factory=dict, hash=False, compare=True)
    start: StartSpec | None = None
    tool: ToolSpec | None = None
    patches: tuple[PatchSpec, ...] = ()
    scatter: tuple[ScatterSpec, ...] = ()
    physics: PhysicsSpec | None = None
    settle_s: float = 0.0
    scorer: ComponentSpec | None = None
    disturbances: tuple[Disturbance, ...] = ()

    def to_dict(self) -> dict:
        """Plain data (lists, numbers, strings); optional fields left at their default are left out, so the
        dicts of the study's scenes are the same as before these fields existed."""
        data = {"name": self.name, "objects": tuple(_plain(o) for o in self.objects),
                "spots": tuple(_plain(s) for s in self.spots), "marker_size_m": self.marker_size_m}
        if self.markers:
            data["markers"] = {m.marker_id: {k: v for k, v in _plain(m).items() if k != "marker_id"}
                               for m in self.markers}
        if self.table is not None:
            data["table"] = asdict(self.table)
        if self.particle is not None:
            data["particle"] = asdict(self.particle)
        for key in ("start", "tool", "physics"):
            if getattr(self, key) is not None:
                data[key] = _plain(getattr(self, key))
        for key in ("patches", "scatter"):
            if getattr(self, key):
                data[key] = [_plain(item) for item in getattr(self, key)]
        if self.settle_s:
            data["settle_s"] = self.settle_s
        if self.scorer is not None:
            data["scorer"] = self.scorer.to_data()
        if self.disturbances:
            data["disturbances"] = [d.to_dict() for d in self.disturbances]
        data.update(self.kinematic)
        return data

    @classmethod
    def from_dict(cls, data: dict) -> SceneSpec:
        """The spec of ``data`` (as :meth:`to_dict` writes it); ValueError on unknown keys or bad values."""
        known = {"name", "objects", "spots", "marker_size_m", "markers", "table", "particle", "start", "tool",
                 "patches", "scatter", "physics", "settle_s", "scorer", "disturbances", *KINEMATIC_KEYS}
        unknown = set(data) - known
        if unknown:
            raise ValueError(f"unknown scene keys {sorted(map(str, unknown))} (known: {sorted(known)})")
        objects = tuple(_object(o) for o in data.get("objects") or ())
        spots = tuple(SpotSpec(**_tuples(s, "xy")) for s in data.get("spots") or ())
        markers = tuple(MarkerSpec(int(k), **_tuples(v, "position", "rpy_deg", "quaternion", "grasp_point"))
                        for k, v in (data.get("markers") or {}).items())
        table = data.get("table")
        particle = data.get("particle")
        start, tool, physics = data.get("start"), data.get("tool"), data.get("physics")
        return cls(str(data.get("name", "scene")), objects, spots, float(data.get("marker_size_m", MARKER_SIZE_M)),
                   markers, None if table is None else TableSpec(**_tuples(table, "size", "center_xy")),
                   None if particle is None else ParticleSettings(**particle),
                   {k: data[k] for k in KINEMATIC_KEYS if k in data},
                   None if start is None else StartSpec(**_tuples(start, "position", "rpy_deg", "quaternion")),
                   None if tool is None else _tool(tool),
                   tuple(PatchSpec(**_tuples(p, "xy", "size", "color")) for p in data.get("patches") or ()),
                   tuple(_scatter(s) for s in data.get("scatter") or ()),
                   None if physics is None else PhysicsSpec(**physics),
                   float(data.get("settle_s", 0.0)),
                   None if data.get("scorer") is None else ComponentSpec.from_data(data["scorer"]),
                   tuple(parse_disturbance(d) for d in data.get("disturbances") or ()))

    def object_named(self, name: str) -> ObjectSpec | None:
        """The object called ``name``, or None."""
        return next((o for o in self.objects if o.name == name), None)

    def marker_ids(self) -> dict[str, int]:
        """Tag id of every tagged object and spot, by name."""
        ids = {o.name: o.marker_id for o in self.objects if o.marker_id is not None}
        ids.update({s.name: s.marker_id for s in self.spots})
        return ids

    def tag_size(self, size_m: float | None) -> float:
        return self.marker_size_m if size_m is None else float(size_m)


def _plain(spec) -> dict:
    """A dataclass as :func:`dataclasses.asdict` writes it, without the optional fields that are None
    (``marker_id`` stays: it was always written)."""
    out = {}
    for f in fields(spec):
        value = getattr(spec, f.name)
        if value is None and f.default is None and f.name != "marker_id":
            continue
        out[f.name] = {k: v for k, v in asdict(value).items() if v is not None} if is_dataclass(value) else value
    return out


def _tuples(data: dict, *keys: str) -> dict:
    if not isinstance(data, dict):
        raise ValueError(f"expected a mapping, got {data!r}")
    return {k: (tuple(float(x) for x in v) if k in keys and v is not None else v) for k, v in data.items()}


def _tool(data: dict) -> ToolSpec:
    values = _tuples(data, "size", "color")
    if values.get("contact") is not None:
        values["contact"] = ContactSpec(**values["contact"])
    if values.get("weld") is not None:
        values["weld"] = WeldSpec(**values["weld"])
    return ToolSpec(**values)


def _scatter(data: dict) -> ScatterSpec:
    values = _tuples(data, "color")
    values["region"] = RegionSpec(**_tuples(values["region"], "start", "end", "along", "across"))
    return ScatterSpec(**values)


def _object(data: dict) -> ObjectSpec:
    values = _tuples(data, "xy", "size", "color")
    if values.get("tag") is not None:
        values["tag"] = TagPlacement(**_tuples(values["tag"], "position", "rpy_deg"))
    return ObjectSpec(**values)

