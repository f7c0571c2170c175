"""The scene of the PyBullet cell: :func:`build_scene` creates a scene's data
(:class:`~skilldsl.scenes.spec.SceneSpec`, the format both robots share, docs/scenes.md) in a
:class:`~skilldsl.sim.world.World`: its objects, particles and tags. The robot adds what needs the arm in
place (its tool, then patches and scattered parts: :func:`add_fixtures`, :mod:`skilldsl.sim.fixtures`).

Tags (DICT_6X6_50, 30 mm black square by default, see :mod:`skilldsl.sim.markers`) lie where the scene puts
them: on each object's tag tab at the rim (containers, box), on top of a primitive, where an object's ``tag``
says, on the table (spots), or at a pose of their own (markers). The tag frame is ``object_pose * tag_pose``
with ``tag_pose`` in ``Scene.tag_in_object``, so a task can go from a perceived tag to the object
(:func:`object_from_tag`). Containers (cup, bottle, glass) carry the tab on their -x side at the rim, 5.4 cm
(cup) from the axis, top face at rim height; the box carries it outside its -x wall at the rim, centre
10.5 cm from the box centre.

The study's scenarios and the random-scene generator are in :mod:`skilldsl.scenes.study` (re-exported here).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from skilldsl.geometry import Pose
from skilldsl.scenes.load import default_scene, load_scene, register_default_scene  # noqa: F401
from skilldsl.scenes.shapes import default_tag_face
from skilldsl.scenes.spec import (  # noqa: F401 - the scene format, re-exported for the cell's users
    KINEMATIC_KEYS,
    MARKER_SIZE_M,
    MarkerSpec,
    ObjectSpec,
    SceneSpec,
    SpotSpec,
    TableSpec,
)
from skilldsl.scenes.study import (  # noqa: F401
    BOX_MARKER,
    CONTAINER_MARKER,
    DEFAULT_PARTICLES,
    GLASS_MARKER,
    SPOT_MARKERS,
    pour_scene,
    random_scene,
    study_scenarios,
)
from skilldsl.sim.fixtures import ScatterError, make_ring, mount_tool, paint_patch, scatter
from skilldsl.sim.objects import (
    CONTAINER_SHAPES,
    ParticleSpec,
    SimObject,
    fill_particles,
    load_file_object,
    make_box,
    make_container,
    make_primitive,
)
from skilldsl.sim.world import World

#: A TCP pose from which the wrist camera sees the tags of every standard and random scene (checked on the
#: four scenarios and random scenes 0-19): 46 cm above the table over its middle, pointing down, turned
#: 90 deg so that the image's long side spans the table's width. The arm's home pose is this pose.
LOOK_POSE = Pose([0.36, 0.0, 0.46], [1.0, 0.0, 0.0, 0.0]).rotated([0.0, 0.0, 1.0], np.pi / 2, frame="world")


@dataclass
class Scene:
    """A scene built in a world: its objects by name, the tag handles by id, the tool's body (None: no tool)
    and the bodies of each scatter group by name."""

    spec: SceneSpec
    objects: dict[str, SimObject] = field(default_factory=dict)
    markers: dict = field(default_factory=dict)       # marker id -> skilldsl.sim.markers.MarkerHandle
    tag_in_object: dict[int, Pose] = field(default_factory=dict)
    sizes: dict[int, float] = field(default_factory=dict)    # marker id -> side of its black square [m]
    tool: int | None = None
    groups: dict[str, list[int]] = field(default_factory=dict)

    def marker_sizes(self) -> dict[int, float]:
        return {marker_id: self.sizes.get(marker_id, self.spec.marker_size_m) for marker_id in self.markers}

    def particles(self) -> list[int]:
        return [b for o in self.objects.values() for b in o.particles]


def object_from_tag(tag_pose: Pose, tag_in_object: Pose) -> Pose:
    """Object frame (bottom centre) from a perceived tag pose and the tag's pose in the object frame."""
    return tag_pose * tag_in_object.inverse()


def build_scene(world: World, spec: SceneSpec, rng: np.random.Generator | None = None,
                particle: ParticleSpec | None = None) -> Scene:
    """Create ``spec``'s objects, particles and tags in ``world`` (whose table the spec's ``table`` sized:
    :func:`world_table`). ``particle`` overrides the spec's particle settings."""
    from skilldsl.sim import markers as tag_quads  # OpenCV: imported when a scene is built, not before

    refuse_kinematic_only(spec)
    if particle is None and spec.particle is not None:
        particle = ParticleSpec(spec.particle.radius, spec.particle.mass, spec.particle.friction)
    scene = Scene(spec)
    for o in spec.objects:
        if o.name in scene.objects:
            raise ValueError(f"scene {spec.name!r} has two objects called {o.name!r}")
        obj = _make_object(world, o)
        if o.graspable:             # the robot carries it: held once both finger pads touch it, as a container
            obj.assist_grasp = True
        if o.particles:
            obj.particles = fill_particles(world, obj, o.particles, particle)
        scene.objects[o.name] = obj
        face = obj.tag_pose if o.tag is None and obj.tag_pose is not None else default_tag_face(o)
        if o.marker_id is not None and face is not None:
            size = spec.tag_size(o.tag.size_m if o.tag is not None else None)
            _add_marker(scene, o.marker_id, size, tag_quads.attach_marker(
                world.client, obj.body, o.marker_id, size, face))
            scene.tag_in_object[o.marker_id] = scene.markers[o.marker_id].local_pose   # includes the quad's lift
    for s in spec.spots:
        _add_fixed(world, scene, s.marker_id, spec.tag_size(s.size_m), s.pose())
        scene.tag_in_object[s.marker_id] = s.pose().inverse() * scene.markers[s.marker_id].local_pose
    for m in spec.markers:
        if m.visible:
            _add_fixed(world, scene, m.marker_id, spec.tag_size(m.size_m), m.pose())
    return scene


def _make_object(world: World, o: ObjectSpec) -> SimObject:
    if o.kind == "box":
        return make_box(world, o.name, o.pose())
    if o.kind in CONTAINER_SHAPES:
        return make_container(world, o.name, o.kind, o.pose())
    if o.kind == "block":
        return make_primitive(world, o.name, o.kind, o.pose(), o.size, 0.1 if o.mass is None else o.mass, o.color)
    if o.kind == "cylinder":
        diameter = 2 * o.radius
        return make_primitive(world, o.name, o.kind, o.pose(), (diameter, diameter, o.height),
                              0.1 if o.mass is None else o.mass, o.color)
    if o.kind == "ring":
        return make_ring(world, o)
    if o.kind in ("urdf", "mesh"):
        return load_file_object(world, o.name, o.kind, o.file, o.pose(), o.scale or 1.0, o.mass, o.color)
    raise ValueError(f"unknown object kind {o.kind!r} (cup, bottle, glass, box, block, cylinder, ring, urdf, mesh)")


#: the random stream of a cell's scattered parts: ``numpy.random.default_rng([seed, SCATTER_STREAM])``
SCATTER_STREAM = 61


def add_fixtures(world: World, scene: Scene, arm, seed: int) -> None:
    """Add what ``scene``'s spec puts on the arm and the table once the arm is in place: the tool (welded
    where the TCP is), the patches, then the scattered parts, drawn from ``seed``."""
    spec = scene.spec
    if spec.tool is not None:
        scene.tool = mount_tool(world, arm, spec.tool)
    for patch in spec.patches:
        paint_patch(world, patch)
    rng = np.random.default_rng([seed, SCATTER_STREAM])
    for group in spec.scatter:
        try:
            scene.groups[group.name] = scatter(world, group, rng)
        except ScatterError as error:
            raise ValueError(f"scene {spec.name!r}: {error}") from None


def refuse_kinematic_only(spec: SceneSpec) -> None:
    """The PyBullet cell cannot honour the kinematic robot's options nor carry a bare tag."""
    if spec.kinematic:
        raise ValueError(f"scene {spec.name!r}: {', '.join(sorted(spec.kinematic))} apply only to the kinematic "
                         "robot (the simulated cell's arm, workspace and F/T sensor are its own)")
    carried = [m.marker_id for m in spec.markers if m.graspable]
    if carried:
        raise ValueError(f"scene {spec.name!r}: graspable markers {carried} need an object in the simulated "
                         "cell; put the tag on an object (objects: ... marker_id)")


def world_table(spec: SceneSpec) -> dict:
    """The :class:`~skilldsl.sim.world.WorldConfig` settings of the spec's table (none: the default table)."""
    if spec.table is None:
        return {}
    return {"table_half_extents": tuple(v / 2 for v in spec.table.size), "table_center_xy": spec.table.center_xy}


def _add_fixed(world: World, scene: Scene, marker_id: int, size: float, pose: Pose) -> None:
    from skilldsl.sim import markers as tag_quads

    _check_new_marker(scene, marker_id)
    _add_marker(scene, marker_id, size, tag_quads.add_fixed_marker(world.client, marker_id, size, pose))


def _add_marker(scene: Scene, marker_id: int, size: float, handle) -> None:
    _check_new_marker(scene, marker_id)
    scene.markers[marker_id] = handle
    scene.sizes[marker_id] = size


def _check_new_marker(scene: Scene, marker_id: int) -> None:
    if marker_id in scene.markers:
        raise ValueError(f"scene {scene.spec.name!r} uses tag {marker_id} twice")
