"""Geometry of the cell's built-in objects, without a simulator: container and box shapes and where their
tags lie in the object frame (the PyBullet cell builds its bodies from these; the kinematic robot places
its markers with the same numbers, so both robots see a scene's tags at the same poses).

Every object's frame is at the centre of its bottom face, z up. A tag pose is the face it lies on (z out of
the face); the drawn quad sits :data:`TAG_LIFT_M` above it, and that lifted pose is what a camera perceives.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from skilldsl.geometry import Pose

#: Height [m] of a tag's drawn square above the face it lies on (see skilldsl.sim.markers).
TAG_LIFT_M = 0.0005
TAB_THICKNESS = 0.003


@dataclass(frozen=True)
class ContainerShape:
    """Geometry [m] of a cylindrical container made of ``segments`` wall slabs."""

    inner_radius: float
    height: float
    wall: float = 0.006
    floor: float = 0.006
    segments: int = 12           # at most 14: a compound shape holds 16 children (walls + floor + tab)
    mass: float = 0.15            # kg, without particles
    tab: float = 0.046            # side of the square tag tab [m]; 0 for none
    color: tuple[float, float, float, float] = (0.85, 0.3, 0.25, 1.0)

    @property
    def outer_radius(self) -> float:
        return self.inner_radius + self.wall


CUP = ContainerShape(inner_radius=0.026, height=0.09)
BOTTLE = ContainerShape(inner_radius=0.024, height=0.14, mass=0.2, color=(0.25, 0.55, 0.3, 1.0))
GLASS = ContainerShape(inner_radius=0.026, height=0.10, mass=0.12, color=(0.6, 0.75, 0.9, 1.0))
CONTAINER_SHAPES = {"cup": CUP, "bottle": BOTTLE, "glass": GLASS}


@dataclass(frozen=True)
class BoxShape:
    """An open receiving box: ``size`` (x, y, z) outer dimensions [m], ``wall`` thickness [m]."""

    size: tuple[float, float, float] = (0.16, 0.20, 0.06)
    wall: float = 0.015
    tab: float = 0.046
    color: tuple[float, float, float, float] = (0.3, 0.4, 0.75, 1.0)


@dataclass(frozen=True)
class RingShape:
    """The ring of the peg-in-ring cell [m]: a hole of ``inner_radius``, ``outer_radius``, ``height``, built of
    ``segments`` wall slabs (a multiple of 16)."""

    inner_radius: float = 0.020
    outer_radius: float = 0.034
    height: float = 0.015
    segments: int = 48
    friction: float = 0.3
    color: tuple[float, float, float, float] = (0.75, 0.6, 0.2, 1.0)


RING = RingShape()


@dataclass(frozen=True)
class PegShape:
    """The peg of the peg-in-ring cell [m]: ``radius`` (1 mm radial clearance in the ring's hole), ``length``,
    a 45 deg ``chamfer`` at its tip, ``mass`` [kg], and ``top_in_tcp``: where its top face sits along the TCP z
    axis (negative: behind the TCP)."""

    radius: float = 0.019
    length: float = 0.070
    chamfer: float = 0.006
    mass: float = 0.05
    top_in_tcp: float = -0.030
    friction: float = 0.3

    @property
    def tip_in_tcp(self) -> float:
        """Distance [m] of the peg tip from the TCP along the TCP z axis (the tool axis)."""
        return self.top_in_tcp + self.length


PEG = PegShape()


def yaw_quaternion(angle: float) -> tuple[float, float, float, float]:
    return (0.0, 0.0, float(np.sin(angle / 2)), float(np.cos(angle / 2)))


def container_tab_centre(shape: ContainerShape, tab_yaw: float = np.pi) -> tuple[float, float, float]:
    """Centre of a container's tag tab plate (``tab_yaw`` [rad]: the direction it sticks out, pi = -x)."""
    reach = shape.outer_radius + shape.tab / 2 - 0.002
    return (reach * np.cos(tab_yaw), reach * np.sin(tab_yaw), shape.height - TAB_THICKNESS / 2)


def container_tag_pose(shape: ContainerShape, tab_yaw: float = np.pi) -> Pose | None:
    """The tag face on the tab, x along the outward direction turned so the tag reads upright from the
    robot side, z up; None for a container without a tab."""
    if shape.tab <= 0:
        return None
    centre = container_tab_centre(shape, tab_yaw)
    return Pose([centre[0], centre[1], shape.height], yaw_quaternion(tab_yaw + np.pi / 2))


def box_tab_centre(shape: BoxShape) -> tuple[float, float, float]:
    """Centre of the box's tag tab, outside its -x wall at the rim."""
    return (-shape.size[0] / 2 - shape.tab / 2 + 0.001, 0.0, shape.size[2] - TAB_THICKNESS / 2)


def box_tag_pose(shape: BoxShape) -> Pose | None:
    if shape.tab <= 0:
        return None
    centre = box_tab_centre(shape)
    return Pose([centre[0], centre[1], shape.size[2]], yaw_quaternion(-np.pi / 2))


def default_tag_face(spec) -> Pose | None:
    """Where an object's tag lies in its frame (an :class:`~skilldsl.scenes.spec.ObjectSpec`): its ``tag``
    placement if given, else the tab of a container or box, the top face centre of a block or cylinder;
    None for a file object without ``tag``."""
    if spec.tag is not None:
        return spec.tag.pose()
    if spec.kind in CONTAINER_SHAPES:
        return container_tag_pose(CONTAINER_SHAPES[spec.kind])
    if spec.kind == "box":
        return box_tag_pose(BoxShape())
    if spec.kind == "block":
        return Pose([0.0, 0.0, spec.size[2]])
    if spec.kind == "cylinder":
        return Pose([0.0, 0.0, spec.height])
    return None
