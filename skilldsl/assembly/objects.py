"""The peg and the ring of the peg-in-ring assembly (experiment B of the skill-transfer paper).

Both are built from the simulator's primitives (:class:`skilldsl.sim.world.World`). The ring stands on the table (z
= 0) at its centre ``xy``: an annulus of inner radius :attr:`RingShape.inner_radius` (20 mm: a 40 mm hole), made of
``segments`` static wall slabs whose inner faces are tangent to that circle (three compound bodies, PyBullet's
compound shapes hold at most 16 children). Its top edge is sharp.

The peg is a convex cylinder of radius :attr:`PegShape.radius` (19 mm: 1 mm radial clearance) with a 45 deg
chamfer of :attr:`PegShape.chamfer` at its tip, rigidly mounted on the gripper base (the body behind the wrist
F/T sensor) along the tool axis, between the open fingers. The chamfer is what makes a missed insertion
informative: the peg lands with its cone on the ring's inner edge, and the contact force points from the
edge towards the peg's axis (the direction of the hole centre), at a height that grows with the offset.

Collision margins are zero on both so that the geometric 1 mm clearance is the simulated one.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from skilldsl.geometry import Pose

#: a compound shape holds at most 16 children
_MAX_CHILDREN = 16


@dataclass(frozen=True)
class RingShape:
    """Ring geometry [m]: ``inner_radius`` of the hole, ``outer_radius``, ``height``, and wall ``segments``."""

    inner_radius: float = 0.020
    outer_radius: float = 0.034
    height: float = 0.015
    segments: int = 48
    friction: float = 0.3


@dataclass(frozen=True)
class PegShape:
    """Peg geometry [m]: ``radius``, ``length``, 45 deg tip ``chamfer`` (radial = axial size), ``mass`` [kg],
    and ``top_in_tcp``: where the top face of the peg sits along the TCP z axis (negative: behind the TCP)."""

    radius: float = 0.019
    length: float = 0.070
    chamfer: float = 0.006
    mass: float = 0.05
    top_in_tcp: float = -0.030
    sides: int = 64
    friction: float = 0.3

    @property
    def tip_in_tcp(self) -> float:
        """Distance [m] of the peg tip from the TCP along the TCP z axis (the tool axis)."""
        return self.top_in_tcp + self.length


def make_ring(world, xy, shape: RingShape = RingShape()) -> list[int]:
    """Create a static ring centred at ``xy`` [m] on the table of ``world``; returns its bodies."""
    if shape.segments % _MAX_CHILDREN:
        raise ValueError(f"ring segments must be a multiple of {_MAX_CHILDREN}, got {shape.segments}")
    r_mid = (shape.inner_radius + shape.outer_radius) / 2
    half_radial = (shape.outer_radius - shape.inner_radius) / 2
    # Tangential half length reaching the outer circle, so neighbouring slabs overlap and leave no gaps.
    half_tangential = shape.outer_radius * np.tan(np.pi / shape.segments) + 0.0005
    bodies = []
    for first in range(0, shape.segments, _MAX_CHILDREN):
        angles = 2 * np.pi * np.arange(first, first + _MAX_CHILDREN) / shape.segments
        positions = [(r_mid * np.cos(a), r_mid * np.sin(a), shape.height / 2) for a in angles]
        orientations = [(0.0, 0.0, np.sin(a / 2), np.cos(a / 2)) for a in angles]
        half = [(half_radial, half_tangential, shape.height / 2)] * _MAX_CHILDREN
        body = world.add_body(world.box_array_shape(half, positions, orientations), [float(xy[0]), float(xy[1]), 0.0])
        world.paint(body, (0.75, 0.6, 0.2, 1.0))
        world.set_dynamics(body, lateralFriction=shape.friction, collisionMargin=0.0)
        bodies.append(body)
    return bodies


def peg_vertices(shape: PegShape) -> list[tuple[float, float, float]]:
    """Vertices [m] of the peg's convex hull in its own frame: origin at the centre of the top face, z along
    the axis towards the tip."""
    rings = ((0.0, shape.radius), (shape.length - shape.chamfer, shape.radius),
             (shape.length, shape.radius - shape.chamfer))
    angles = np.linspace(0.0, 2 * np.pi, shape.sides, endpoint=False)
    return [(r * np.cos(a), r * np.sin(a), z) for z, r in rings for a in angles]


def mount_peg(world, arm_body: int, flange_link: int, tcp: Pose, shape: PegShape = PegShape()) -> int:
    """Create the peg aligned with the tool axis at the current ``tcp`` pose and weld it to ``flange_link``
    (rigid fixed constraint); it does not collide with the arm. Returns its body."""
    hull = world.hull_shape(peg_vertices(shape), shape.radius, shape.length, (0.7, 0.7, 0.75, 1.0))  # drawn round
    top = tcp * Pose([0.0, 0.0, shape.top_in_tcp])
    body = world.add_body(hull, top.position.tolist(), top.quaternion.tolist(), shape.mass)
    world.set_dynamics(body, lateralFriction=shape.friction, collisionMargin=0.0)
    world.ignore_collisions(arm_body, body)
    world.weld(arm_body, flange_link, body, top, 1e5, erp=1.0)
    return body
