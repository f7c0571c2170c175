"""What a scene adds to the simulated cell beyond standing objects: the ring, the tool welded to the flange,
painted patches and scattered parts (their data: :mod:`skilldsl.scenes.fixtures`, docs/scenes.md).

The ring is a static annulus of ``segments`` wall slabs whose inner faces are tangent to the hole's circle
(three compound bodies: PyBullet's compound shapes hold at most 16 children); its top edge is sharp. A ``peg``
tool is a convex cylinder with a 45 deg chamfer at its tip; the chamfer is what makes a missed insertion
informative (the peg lands with its cone on the ring's inner edge, and the contact force points towards the
hole's centre). Ring and peg have zero collision margins, so that their geometric clearance is the simulated
one. A tool is a separate rigid body welded to the gripper base (beyond the wrist F/T sensor, which so
measures every force on it) that does not collide with the arm.
"""

from __future__ import annotations

import numpy as np

from skilldsl.geometry import Pose
from skilldsl.scenes.fixtures import PatchSpec, ScatterSpec, ToolSpec
from skilldsl.scenes.shapes import RING, yaw_quaternion
from skilldsl.scenes.spec import ObjectSpec
from skilldsl.sim.objects import SimObject
from skilldsl.sim.world import World

#: a compound shape holds at most 16 children
_MAX_CHILDREN = 16
#: sides of a peg's convex hull
PEG_SIDES = 64
_TOOL_COLORS = {"block": (0.2, 0.6, 0.9, 1.0), "peg": (0.7, 0.7, 0.75, 1.0)}
#: thickness [m] of a painted patch (it lies on the table, its centre half of this above it)
PATCH_THICKNESS = 0.001
#: draws of a scattered part's place before giving up on fitting them all
_SCATTER_TRIES = 20000


class ScatterError(ValueError):
    """The parts of a scatter group do not fit, ``min_gap`` apart, in its region."""


def make_ring(world: World, spec: ObjectSpec) -> SimObject:
    """A static ring of ``spec`` (hole ``radius``, ``outer_radius``, ``height`` [m]) centred at its ``xy``."""
    inner, outer, height = spec.radius, spec.outer_radius, spec.height
    segments = RING.segments
    r_mid = (inner + outer) / 2
    half_radial = (outer - inner) / 2
    # Tangential half length reaching the outer circle, so neighbouring slabs overlap and leave no gaps.
    half_tangential = outer * np.tan(np.pi / segments) + 0.0005
    bodies = []
    for first in range(0, segments, _MAX_CHILDREN):
        angles = 2 * np.pi * np.arange(first, first + _MAX_CHILDREN) / segments
        positions = [(r_mid * np.cos(a), r_mid * np.sin(a), height / 2) for a in angles]
        orientations = [(0.0, 0.0, np.sin(a / 2), np.cos(a / 2)) for a in angles]
        half = [(half_radial, half_tangential, height / 2)] * _MAX_CHILDREN
        pose = spec.pose()
        body = world.add_body(world.box_array_shape(half, positions, orientations),
                              [float(spec.xy[0]), float(spec.xy[1]), 0.0], pose.quaternion.tolist())
        world.paint(body, spec.color or RING.color)
        world.set_dynamics(body, lateralFriction=RING.friction, collisionMargin=0.0)
        bodies.append(body)
    return SimObject(spec.name, "ring", bodies[0], size=(2 * outer, 2 * outer, height), parts=bodies[1:])


def peg_vertices(radius: float, length: float, chamfer: float, sides: int = PEG_SIDES) -> list[tuple]:
    """Vertices [m] of a peg's convex hull in its own frame: origin at the centre of the top face, z along
    the axis towards the tip."""
    rings = ((0.0, radius), (length - chamfer, radius), (length, radius - chamfer))
    angles = np.linspace(0.0, 2 * np.pi, sides, endpoint=False)
    return [(r * np.cos(a), r * np.sin(a), z) for z, r in rings for a in angles]


def mount_tool(world: World, arm, spec: ToolSpec) -> int:
    """Create the tool of ``spec`` where the TCP of ``arm`` now is and weld it to the flange; its body."""
    color = spec.color or _TOOL_COLORS[spec.kind]
    tcp = arm.tcp_pose()
    if spec.kind == "block":
        frame = tcp * Pose([0.0, 0.0, spec.mount + spec.size[2] / 2])    # a block's frame: its centre
        shape = world.box_shape(tuple(v / 2 for v in spec.size), color)
    else:
        frame = tcp * Pose([0.0, 0.0, spec.mount])                        # a peg's frame: its top face
        shape = world.hull_shape(peg_vertices(spec.radius, spec.length, spec.chamfer), spec.radius, spec.length,
                                 color)     # drawn round
    body = world.add_body(shape, frame.position.tolist(), frame.quaternion.tolist(), spec.mass)
    dynamics = {"lateralFriction": spec.friction}
    if spec.contact is not None:
        dynamics.update(contactStiffness=spec.contact.stiffness, contactDamping=spec.contact.damping)
    if spec.kind == "peg":
        dynamics["collisionMargin"] = 0.0
    world.set_dynamics(body, **dynamics)
    world.ignore_collisions(arm.body, body)
    world.weld(arm.body, arm.joints.flange_link, body, frame, spec.weld.max_force, erp=spec.weld.erp)
    return body


def paint_patch(world: World, spec: PatchSpec) -> int:
    """A flat visual patch of ``spec`` on the table (no collision shape); its body."""
    shape = world.box_shape([spec.size[0] / 2, spec.size[1] / 2, PATCH_THICKNESS / 2], spec.color, collision=False)
    return world.add_body(shape, [float(spec.xy[0]), float(spec.xy[1]), PATCH_THICKNESS / 2],
                          list(yaw_quaternion(np.radians(spec.yaw_deg))))


def scatter_places(spec: ScatterSpec, rng: np.random.Generator) -> np.ndarray:
    """(count, 2) places [m] in the group's region, at least ``min_gap`` apart, drawn from ``rng``."""
    region = spec.region
    start = np.asarray(region.start, dtype=float)
    u, v = region.axes()
    points: list[np.ndarray] = []
    for _ in range(_SCATTER_TRIES):
        if len(points) == spec.count:
            break
        s = rng.uniform(*region.along)
        w = rng.uniform(*region.across)
        candidate = start + s * u + w * v
        if all(np.linalg.norm(candidate - q) >= spec.min_gap for q in points):
            points.append(candidate)
    if len(points) < spec.count:
        raise ScatterError(f"cannot place {spec.count} parts {spec.min_gap} m apart in the region of scatter "
                           f"group {spec.name!r}")
    return np.array(points) if points else np.zeros((0, 2))


def scatter(world: World, spec: ScatterSpec, rng: np.random.Generator) -> list[int]:
    """The cubes of ``spec`` resting on the table at places and yaws drawn from ``rng``; their bodies."""
    places = scatter_places(spec, rng) if spec.count else np.zeros((0, 2))
    yaws = rng.uniform(-np.pi, np.pi, len(places))
    shape = world.box_shape([spec.size / 2] * 3, spec.color)
    bodies = []
    for (x, y), a in zip(places, yaws, strict=True):
        body = world.add_body(shape, [float(x), float(y), spec.size / 2],
                              [0.0, 0.0, float(np.sin(a / 2)), float(np.cos(a / 2))], spec.mass)
        world.set_dynamics(body, lateralFriction=spec.friction, spinningFriction=spec.spinning_friction)
        bodies.append(body)
    return bodies
