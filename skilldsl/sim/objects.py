"""Things on the table: containers with particles (cup, bottle, glass), the receiving box, and grasp help.

Every object's frame is at the centre of its bottom face, z up: a container standing upright on the table at
(x, y) has pose ((x, y, 0), yaw about z). Bodies are created with their centre of mass at that frame, so
``getBasePositionAndOrientation`` returns the object frame itself.

Containers and particles are single rigid bodies in maximal coordinates (about 10% cheaper to simulate
than one-link multibodies). Containers are compound bodies (a floor disc and a ring of wall slabs) with a
horizontal *tag tab* at the rim, a flat plate outside the wall where an ArUco tag can be read by a camera
looking down. Particles are small spheres dropped inside. The fixed box's floor reaches into the table and
the table is 10 cm thick, so that falling particles cannot tunnel through either within a physics step.

:class:`GraspAssist` holds an object in the gripper where friction alone is not stable (a container tilted
to pour): it welds the object to the gripper only while the gripper is closing and both finger pads touch
that same object, and lets go as soon as the gripper opens. It never moves anything the fingers do not hold.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cache

import numpy as np
import pybullet as p

from skilldsl.geometry import Pose
from skilldsl.scenes.shapes import (  # noqa: F401 - the shapes are part of this module's interface
    BOTTLE,
    CONTAINER_SHAPES,
    CUP,
    GLASS,
    TAB_THICKNESS,
    BoxShape,
    ContainerShape,
    box_tab_centre,
    box_tag_pose,
    container_tab_centre,
    container_tag_pose,
    yaw_quaternion,
)
from skilldsl.sim.world import World


@dataclass(frozen=True)
class ParticleSpec:
    """Small spheres: ``radius`` [m], ``mass`` [kg] each."""

    radius: float = 0.0065
    mass: float = 0.003
    friction: float = 0.3
    color: tuple[float, float, float, float] = (0.95, 0.8, 0.2, 1.0)


@dataclass
class SimObject:
    """A body in the scene. ``tag_pose`` is where the tag lies (z out of the face) in the object frame."""

    name: str
    kind: str
    body: int
    tag_pose: Pose | None = None
    graspable: bool = False
    assist_grasp: bool = False
    particles: list[int] = field(default_factory=list)
    size: tuple[float, float, float] = (0.0, 0.0, 0.0)   # bounding box (x, y, z) [m]
    parts: list[int] = field(default_factory=list)      # further bodies of the object (a ring's wall sections)

    def bodies(self) -> list[int]:
        """Every body of the object: its own, its further parts and the particles in it."""
        return [self.body, *self.parts, *self.particles]


def _compound(world: World, boxes: list[tuple[tuple, tuple, tuple]],
              cylinders: list[tuple[float, float, tuple]]) -> tuple[int, int]:
    """Collision and visual shapes of boxes (half extents, position, quaternion) and z cylinders
    (radius, length, position)."""
    kinds = [p.GEOM_BOX] * len(boxes) + [p.GEOM_CYLINDER] * len(cylinders)
    half = [b[0] for b in boxes] + [(0, 0, 0)] * len(cylinders)
    radii = [0.0] * len(boxes) + [c[0] for c in cylinders]
    lengths = [0.0] * len(boxes) + [c[1] for c in cylinders]
    positions = [b[1] for b in boxes] + [c[2] for c in cylinders]
    orientations = [b[2] for b in boxes] + [(0, 0, 0, 1)] * len(cylinders)
    kw = dict(shapeTypes=kinds, halfExtents=half, radii=radii, lengths=lengths, physicsClientId=world.client)
    collision = p.createCollisionShapeArray(collisionFramePositions=positions,
                                            collisionFrameOrientations=orientations, **kw)
    if len(kinds) > 16:
        raise ValueError(f"a compound shape holds at most 16 children, not {len(kinds)}")
    # Colours are set on the body afterwards: createVisualShapeArray crashes (pybullet 3.2.7) when given
    # rgbaColors for more than 16 shapes.
    visual = p.createVisualShapeArray(visualFramePositions=positions, visualFrameOrientations=orientations, **kw)
    return collision, visual


def _paint(world: World, body: int, color) -> None:
    p.changeVisualShape(body, -1, rgbaColor=color, physicsClientId=world.client)


_yaw_quaternion = yaw_quaternion


def make_container(world: World, name: str, kind: str, pose: Pose, tab_yaw: float = np.pi) -> SimObject:
    """A container of ``kind`` (cup, bottle, glass) standing at ``pose``; the tag tab points along
    ``tab_yaw`` [rad] in the object frame (pi: towards -x)."""
    shape = CONTAINER_SHAPES[kind]
    r_mid = shape.inner_radius + shape.wall / 2
    slab = r_mid * np.tan(np.pi / shape.segments) * 1.08 + shape.wall / 2
    wall_h = shape.height - shape.floor
    boxes = []
    for k in range(shape.segments):
        angle = 2 * np.pi * k / shape.segments
        position = (r_mid * np.cos(angle), r_mid * np.sin(angle), shape.floor + wall_h / 2)
        boxes.append(((shape.wall / 2, slab, wall_h / 2), position, _yaw_quaternion(angle)))
    if shape.tab > 0:
        centre = container_tab_centre(shape, tab_yaw)
        boxes.append(((shape.tab / 2, shape.tab / 2, TAB_THICKNESS / 2), centre, _yaw_quaternion(tab_yaw)))
    tag_pose = container_tag_pose(shape, tab_yaw)
    floor = [(shape.outer_radius, shape.floor, (0.0, 0.0, shape.floor / 2))]
    collision, visual = _compound(world, boxes, floor)
    body = p.createMultiBody(shape.mass, collision, visual, pose.position.tolist(), pose.quaternion.tolist(),
                             useMaximalCoordinates=True, physicsClientId=world.client)
    _paint(world, body, shape.color)
    rolling = {"spinningFriction": 0.003, "rollingFriction": 0.0005} if world.config.rolling_friction else {}
    p.changeDynamics(body, -1, lateralFriction=0.9, physicsClientId=world.client, **rolling)
    d = 2 * shape.outer_radius
    return SimObject(name, kind, body, tag_pose, graspable=True, assist_grasp=True, size=(d, d, shape.height))


def fill_particles(world: World, container: SimObject, count: int, spec: ParticleSpec | None = None) -> list[int]:
    """Drop ``count`` spheres inside an upright ``container``, in layers of a hexagonal ring pattern."""
    if count <= 0:
        return []
    spec = spec or ParticleSpec()
    shape = CONTAINER_SHAPES[container.kind]
    base, _ = world.base_pose(container.body)
    pitch = 2.0 * spec.radius + 0.0015
    ring = shape.inner_radius - spec.radius - 0.001
    local = []
    layer = 0
    while len(local) < count:
        z = shape.floor + spec.radius + 0.001 + layer * pitch
        n_ring = max(1, int(2 * np.pi * ring / pitch))
        angles = 2 * np.pi * (np.arange(n_ring) + 0.5 * (layer % 2)) / n_ring
        candidates = [(0.0, 0.0)] + [(ring * np.cos(a), ring * np.sin(a)) for a in angles]
        if ring > 2 * pitch:
            inner = ring / 2
            n_in = max(1, int(2 * np.pi * inner / pitch))
            candidates += [(inner * np.cos(a), inner * np.sin(a)) for a in 2 * np.pi * np.arange(n_in) / n_in]
        local += [(x, y, z) for x, y in candidates]
        layer += 1
    positions = [(base + np.array(xyz)).tolist() for xyz in local[:count]]
    sphere = p.createCollisionShape(p.GEOM_SPHERE, radius=spec.radius, physicsClientId=world.client)
    visual = p.createVisualShape(p.GEOM_SPHERE, radius=spec.radius, rgbaColor=spec.color,
                                 physicsClientId=world.client)
    bodies = p.createMultiBody(spec.mass, sphere, visual, batchPositions=positions, useMaximalCoordinates=True,
                               physicsClientId=world.client)
    bodies = list(bodies) if isinstance(bodies, list | tuple) else [bodies]
    # No continuous collision detection: Bullet sweeps a body only when it moves more than its
    # ccdMotionThreshold in a step, and PyBullet's changeDynamics cannot set that threshold (it stays 0, off),
    # so the swept-sphere radius once given here did nothing: episodes are bit-identical without it. The
    # table is thick enough without CCD (sim.world).
    rolling = {"rollingFriction": 0.0002} if world.config.rolling_friction else {}
    for body in bodies:
        p.changeDynamics(body, -1, lateralFriction=spec.friction, physicsClientId=world.client, **rolling)
    return bodies


def make_box(world: World, name: str, pose: Pose, shape: BoxShape | None = None) -> SimObject:
    """A fixed open box at ``pose`` (bottom centre); its tag tab sticks out of the -x wall at the rim."""
    shape = shape or BoxShape()
    sx, sy, sz = (s / 2 for s in shape.size)
    w = shape.wall / 2
    q0 = (0.0, 0.0, 0.0, 1.0)
    sink = 0.05    # the (fixed) floor reaches 5 cm into the table: thick enough that falling particles never
    #                cross it within a physics step; fixed bodies do not collide with the table
    boxes = [
        ((sx, sy, w + sink / 2), (0, 0, w - sink / 2), q0),
        ((w, sy, sz), (sx - w, 0, sz), q0), ((w, sy, sz), (-sx + w, 0, sz), q0),
        ((sx, w, sz), (0, sy - w, sz), q0), ((sx, w, sz), (0, -sy + w, sz), q0),
    ]
    if shape.tab > 0:
        boxes.append(((shape.tab / 2, shape.tab / 2, TAB_THICKNESS / 2), box_tab_centre(shape), q0))
    tag_pose = box_tag_pose(shape)
    collision, visual = _compound(world, boxes, [])
    body = p.createMultiBody(0.0, collision, visual, pose.position.tolist(), pose.quaternion.tolist(),
                             physicsClientId=world.client)
    _paint(world, body, shape.color)
    p.changeDynamics(body, -1, lateralFriction=0.6, physicsClientId=world.client)
    return SimObject(name, "box", body, tag_pose, size=tuple(shape.size))


class GraspAssist:
    """Welds an ``assist_grasp`` object to the gripper while both fingers touch it and the gripper closes.

    ``update(closing, left, right)`` is called every control step with whether the gripper is commanded
    to close and the bodies each finger pad touches (the arm's own contact sensing).
    """

    def __init__(self, world: World, robot_body: int, flange_link: int, max_force: float = 300.0,
                 contactless_links: tuple[int, ...] = ()) -> None:
        self.world, self.robot_body, self.flange_link = world, robot_body, flange_link
        self.max_force = max_force
        # The weld holds the object; the finger links' contacts with it would only fight the weld (and are the
        # most expensive contacts of a pour: ~100-vertex hulls against the container's wall slabs), so these
        # links do not collide with a welded object until it is released.
        self.contactless_links = tuple(contactless_links)
        self.assisted: set[int] = set()
        self.constraint: int | None = None
        self.held_body: int | None = None

    def update(self, closing: bool, left: set[int], right: set[int]) -> None:
        if self.constraint is not None:
            if not closing:
                self.release()
            return
        if not closing:
            return
        common = sorted(left & right & self.assisted)
        if common:
            self._weld(common[0])

    def _weld(self, body: int, obj: Pose | None = None) -> None:
        """Hold ``body`` at pose ``obj`` (default: where it is) in the flange's frame."""
        c = self.world.client
        state = p.getLinkState(self.robot_body, self.flange_link, computeForwardKinematics=True, physicsClientId=c)
        link_com = Pose(state[0], state[1])     # constraint frames are relative to centres of mass
        if obj is None:
            obj = Pose(*self.world.base_pose(body))
        relative = link_com.inverse() * obj
        self.constraint = p.createConstraint(
            self.robot_body, self.flange_link, body, -1, p.JOINT_FIXED, [0, 0, 0],
            parentFramePosition=relative.position.tolist(), childFramePosition=[0, 0, 0],
            parentFrameOrientation=relative.quaternion.tolist(), childFrameOrientation=[0, 0, 0, 1],
            physicsClientId=c)
        p.changeConstraint(self.constraint, maxForce=self.max_force, physicsClientId=c)
        self.held_body = body
        self._collide_links(body, False)

    def _collide_links(self, body: int, enable: bool) -> None:
        for link in self.contactless_links:
            p.setCollisionFilterPair(self.robot_body, body, link, -1, int(enable), physicsClientId=self.world.client)

    def turn(self, axis, angle_rad: float, pivot) -> None:
        """Turn the held body by ``angle_rad`` about ``axis`` through ``pivot`` (world frame): the weld is made
        again there and the body swings to it, as a container slipping between the finger pads does."""
        pivot = np.asarray(pivot, dtype=float)
        self._move_held(Pose(pivot).rotated(axis, angle_rad, frame="world") * Pose(-pivot))

    def shift(self, offset) -> None:
        """Move the held body by ``offset`` (3,) [m] (world frame): the weld is made again there and the body
        slides to it, as a container sliding along the finger pads does."""
        self._move_held(Pose(np.asarray(offset, dtype=float)))

    def _move_held(self, motion: Pose) -> None:
        body = self.held_body
        target = motion * Pose(*self.world.base_pose(body))
        p.removeConstraint(self.constraint, physicsClientId=self.world.client)
        self._weld(body, target)

    def release(self) -> None:
        if self.constraint is not None:
            p.removeConstraint(self.constraint, physicsClientId=self.world.client)
            self._collide_links(self.held_body, True)
        self.constraint, self.held_body = None, None


def make_primitive(world: World, name: str, kind: str, pose: Pose, size: tuple[float, float, float],
                   mass: float, color=None) -> SimObject:
    """A ``block`` (``size`` x, y, z) or ``cylinder`` (``size`` = diameter, diameter, height) standing at
    ``pose``; ``mass`` 0 fixes it in place."""
    c = world.client
    half = (size[0] / 2, size[1] / 2, size[2] / 2)
    if kind == "block":
        collision, visual = _compound(world, [(half, (0.0, 0.0, half[2]), (0, 0, 0, 1))], [])
    else:
        collision = p.createCollisionShape(p.GEOM_CYLINDER, radius=half[0], height=size[2],
                                           collisionFramePosition=[0, 0, half[2]], physicsClientId=c)
        visual = p.createVisualShape(p.GEOM_MESH, physicsClientId=c, **_cylinder_mesh(half[0], size[2]))
    body = p.createMultiBody(mass, collision, visual, pose.position.tolist(), pose.quaternion.tolist(),
                             physicsClientId=c)
    _paint(world, body, color or (0.8, 0.6, 0.3, 1.0))
    p.changeDynamics(body, -1, lateralFriction=0.9, physicsClientId=c)
    return SimObject(name, kind, body, graspable=mass > 0, size=tuple(size))


# made once per size: PyBullet keeps a reference to the lists of mesh data (see skilldsl.sim.markers._quad_mesh)
@cache
def _cylinder_mesh(radius: float, height: float, segments: int = 32) -> dict:
    """A flat-topped cylinder from z = 0 to ``height`` as a mesh (PyBullet's renderer draws GEOM_CYLINDER
    visuals with rounded caps, which would hide a tag lying on the top face)."""
    angles = 2 * np.pi * np.arange(segments) / segments
    ring = [(radius * np.cos(a), radius * np.sin(a)) for a in angles]
    vertices = [[0.0, 0.0, 0.0], [0.0, 0.0, height]] + [[x, y, z] for z in (0.0, height) for x, y in ring]
    normals = [[0.0, 0.0, -1.0], [0.0, 0.0, 1.0]] + [[x / radius, y / radius, 0.0] for _ in range(2) for x, y in ring]
    indices = []
    for k in range(segments):
        b0, b1 = 2 + k, 2 + (k + 1) % segments
        t0, t1 = b0 + segments, b1 + segments
        indices += [0, b1, b0, 1, t0, t1, b0, b1, t1, b0, t1, t0]   # bottom, top, side (counter-clockwise out)
    return {"vertices": vertices, "indices": indices, "normals": normals}


def load_file_object(world: World, name: str, kind: str, path: str, pose: Pose, scale: float = 1.0,
                     mass: float | None = None, color=None) -> SimObject:
    """A ``urdf`` file (``mass`` 0: fixed base; else the file's masses) or a ``mesh`` (.obj; ``mass``
    default 0.1 kg, 0: fixed) at ``pose``."""
    c = world.client
    if kind == "urdf":
        body = world.load_urdf(path, pose.position.tolist(), pose.quaternion.tolist(), globalScaling=scale,
                               useFixedBase=mass == 0)
    else:
        mesh = dict(shapeType=p.GEOM_MESH, fileName=path, meshScale=[scale] * 3)
        collision = p.createCollisionShape(physicsClientId=c, **mesh)
        visual = p.createVisualShape(physicsClientId=c, rgbaColor=color or (0.7, 0.7, 0.7, 1.0), **mesh)
        body = p.createMultiBody(0.1 if mass is None else mass, collision, visual, pose.position.tolist(),
                                 pose.quaternion.tolist(), physicsClientId=c)
    if body < 0:
        raise ValueError(f"PyBullet could not load {path}")
    if color is not None and kind == "urdf":
        _paint(world, body, color)
    low, high = p.getAABB(body, -1, physicsClientId=c)
    return SimObject(name, kind, body, graspable=mass != 0,
                     size=tuple(float(h - lo) for lo, h in zip(low, high, strict=True)))
