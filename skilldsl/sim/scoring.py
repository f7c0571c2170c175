"""Ground truth of the simulated cell, FOR SCORING ONLY.

This module reads the simulator's true object, tag, part and particle poses and contacts to decide whether a
skill did its job; scorers (:mod:`skilldsl.evaluation.judge`, the experiments' cells) and the virtual teacher read
ground truth through it and nowhere else. The control side (skill leaves, goal expressions, the robot
interface) must never import it (tests/architecture/test_truth.py): goals come from perception of rendered
images. The success checks follow the issue:

* PICK: the object is lifted (its bottom at least ``min_lift`` above the table) and sits between the fingers
  (both finger pads touch it);
* PLACE: the object is within 1.5 cm and 10 deg of the target pose, upright (tilt below 10 deg), standing on
  something and released (no finger touches it);
* POUR: at least 80% of the particles are inside the receiving box;
* any skill fails on an arm collision: a contact of an arm link with the table or an object (the fingers may
  touch graspable objects, nothing else). :class:`CollisionMonitor` records them during a run.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pybullet as p

from skilldsl.geometry import Pose
from skilldsl.robot.base import MarkerObservation
from skilldsl.sim.kinematics import link_names
from skilldsl.sim.markers import marker_pose_ground_truth
from skilldsl.sim.objects import CONTAINER_SHAPES, BoxShape

PLACE_POSITION_TOL_M = 0.015
PLACE_ANGLE_TOL_DEG = 10.0
POUR_SUCCESS_FRACTION = 0.8


def object_pose(robot, name: str) -> Pose:
    """True pose of object ``name`` (bottom centre frame) in the base frame."""
    obj = robot.scene.objects[name]
    return Pose(*robot.world.base_pose(obj.body))


def tilt_deg(pose: Pose) -> float:
    """Angle [deg] between an object's z axis and the vertical."""
    z = pose.rotation.apply([0.0, 0.0, 1.0])
    return float(np.degrees(np.arccos(np.clip(z[2], -1.0, 1.0))))


def fingers_touching(robot, name: str) -> tuple[bool, bool]:
    """Whether the left and right finger pads touch object ``name`` (true contacts)."""
    body = robot.scene.objects[name].body
    client, arm = robot.world.client, robot.arm
    return tuple(bool(p.getContactPoints(bodyA=arm.body, bodyB=body, linkIndexA=link, physicsClientId=client))
                 for link in arm.joints.finger_links)


def grasped(robot, name: str) -> bool:
    """Object ``name`` is between both fingers, or welded to the gripper by the grasp assist (which only
    happens with both fingers on it)."""
    return all(fingers_touching(robot, name)) or robot.grasp.held_body == robot.scene.objects[name].body


def lifted_between_fingers(robot, name: str, min_lift: float = 0.02) -> bool:
    """PICK success: ``name`` is off the table by ``min_lift`` [m] and :func:`grasped`."""
    return bool(grasped(robot, name) and object_pose(robot, name).position[2] >= min_lift)


def true_marker_pose(robot, marker_id: int) -> Pose | None:
    """True pose of tag ``marker_id`` (centre of its face) in the base frame; None if the scene has no such tag."""
    handle = robot.scene.markers.get(marker_id)
    return None if handle is None else marker_pose_ground_truth(robot.world.client, handle)


class TruthRobot:
    """``robot`` as an expression sees it, except that every tag is seen exactly where it truly is (to
    evaluate a goal expression on the true scene)."""

    def __init__(self, robot):
        self._robot = robot

    def observe_markers(self) -> dict[int, MarkerObservation]:
        return {marker_id: MarkerObservation(marker_id, true_marker_pose(self._robot, marker_id), self._robot.time)
                for marker_id in self._robot.scene.markers}

    def __getattr__(self, name: str):
        return getattr(self._robot, name)


def placed(robot, name: str, target: Pose, position_tol: float = PLACE_POSITION_TOL_M,
           angle_tol_deg: float = PLACE_ANGLE_TOL_DEG) -> tuple[bool, str]:
    """PLACE success and why not: within tolerance of ``target``, upright, released."""
    pose = object_pose(robot, name)
    distance, angle = pose.distance_to(target)
    if any(fingers_touching(robot, name)) or robot.grasp.held_body == robot.scene.objects[name].body:
        return False, "the object was not released"
    if tilt_deg(pose) > angle_tol_deg:
        return False, f"the object is not upright (tilted {tilt_deg(pose):.1f} deg)"
    if distance > position_tol or angle > angle_tol_deg:
        return False, f"the object is {distance * 100:.1f} cm / {angle:.1f} deg from the target"
    return True, f"placed {distance * 100:.1f} cm / {angle:.1f} deg from the target"


def resting_on(robot, name: str, support: str, angle_tol_deg: float = PLACE_ANGLE_TOL_DEG,
               height_tol: float = 0.01) -> tuple[bool, str]:
    """STACK success and why not: ``name`` released, upright, standing on the top face of ``support`` (a block,
    cylinder or container: its bottom centre over the face, within ``height_tol`` [m] of its height)."""
    pose, base = object_pose(robot, name), object_pose(robot, support)
    if any(fingers_touching(robot, name)) or robot.grasp.held_body == robot.scene.objects[name].body:
        return False, f"the {name} was not released"
    if tilt_deg(pose) > angle_tol_deg:
        return False, f"the {name} is not upright (tilted {tilt_deg(pose):.1f} deg)"
    spec = next(o for o in robot.scene.spec.objects if o.name == support)
    top, inside = _top_face(spec)
    local = (base.inverse() * pose).position
    off = float(np.hypot(local[0], local[1]))
    if not inside(local[:2]):
        return False, f"the {name} is beside the {support} ({off * 100:.1f} cm from its top's centre)"
    if abs(local[2] - top) > height_tol:
        return False, f"the {name}'s bottom is {(local[2] - top) * 100:+.1f} cm from the {support}'s top"
    return True, f"on the {support}, {off * 100:.1f} cm from its top's centre"


def _top_face(spec) -> tuple[float, object]:
    """Height [m] of an object's top face and a test of whether a point (x, y) of its frame lies over it."""
    if spec.kind == "block":
        half = np.asarray(spec.size[:2]) / 2
        return spec.size[2], lambda xy: bool(np.all(np.abs(xy) <= half))
    if spec.kind == "cylinder":
        return spec.height, lambda xy: bool(np.hypot(*xy) <= spec.radius)
    if spec.kind in CONTAINER_SHAPES:
        shape = CONTAINER_SHAPES[spec.kind]
        return shape.height, lambda xy: bool(np.hypot(*xy) <= shape.outer_radius)
    box = BoxShape()
    return box.size[2], lambda xy: bool(np.all(np.abs(xy) <= np.asarray(box.size[:2]) / 2))


def _inside_fraction(robot, points: np.ndarray, frame: Pose, half_xy: tuple[float, float], z_range) -> float:
    if len(points) == 0:
        return 0.0
    local = frame.inverse().rotation.apply(points) + frame.inverse().position
    inside = ((np.abs(local[:, 0]) <= half_xy[0]) & (np.abs(local[:, 1]) <= half_xy[1])
              & (local[:, 2] >= z_range[0]) & (local[:, 2] <= z_range[1]))
    return float(np.mean(inside))


def body_positions(robot, bodies) -> np.ndarray:
    """True positions (N, 3) [m] of ``bodies`` (an experiment's parts)."""
    client = robot.world.client
    return np.array([p.getBasePositionAndOrientation(b, physicsClientId=client)[0] for b in bodies])


def particle_positions(robot, container: str | None = None) -> np.ndarray:
    """True positions (N, 3) [m] of the particles (of one container, or all)."""
    objects = [robot.scene.objects[container]] if container else list(robot.scene.objects.values())
    bodies = [b for o in objects for b in o.particles]
    return np.array([robot.world.base_pose(b)[0] for b in bodies]).reshape(-1, 3)


def fraction_in_box(robot, box: str, container: str | None = None, shape: BoxShape | None = None) -> float:
    """Fraction of the particles (of ``container``, or all) inside the box ``box``."""
    shape = shape or BoxShape()
    frame = object_pose(robot, box)
    inner = (shape.size[0] / 2 - shape.wall, shape.size[1] / 2 - shape.wall)
    return _inside_fraction(robot, particle_positions(robot, container), frame, inner, (0.0, shape.size[2] + 0.02))


def fraction_in_container(robot, container: str) -> float:
    """Fraction of ``container``'s particles still inside it (a cylinder test in its own frame)."""
    points = particle_positions(robot, container)
    if len(points) == 0:
        return 0.0
    shape = CONTAINER_SHAPES[robot.scene.objects[container].kind]
    frame = object_pose(robot, container)
    local = frame.inverse().rotation.apply(points) + frame.inverse().position
    inside = (np.hypot(local[:, 0], local[:, 1]) <= shape.inner_radius + 1e-3) & (local[:, 2] >= 0.0) & (
        local[:, 2] <= shape.height + 0.005)
    return float(np.mean(inside))


def pour_succeeded(robot, box: str, container: str | None = None) -> bool:
    """POUR success: at least 80% of the particles in the box."""
    return fraction_in_box(robot, box, container) >= POUR_SUCCESS_FRACTION


@dataclass
class Collision:
    time: float
    link: str
    other: str


@dataclass
class CollisionMonitor:
    """Records arm collisions with the table and objects at every control step of a robot.

    ``monitor = CollisionMonitor.attach(robot)``; ``monitor.collisions`` lists first contacts per
    (link, body) pair. The gripper's fingers touching a graspable object (a container) are grasps, not
    collisions; anything else touching the table (except the arm's base), the box or an object is;
    particles are ignored.
    """

    collisions: list[Collision] = field(default_factory=list)
    _seen: set = field(default_factory=set)

    @classmethod
    def attach(cls, robot) -> CollisionMonitor:
        monitor = cls()
        names = {o.body: name for name, o in robot.scene.objects.items()}
        names[robot.world.table] = "table"
        particles = set(robot.scene.particles())
        graspable = {o.body for o in robot.scene.objects.values() if o.graspable}
        fingers = set(robot.arm.joints.finger_links) | set(robot.arm.joints.gripper)
        base_links = {-1, 0}
        names_of_links = link_names(robot.arm.body, robot.world.client)

        def check(r) -> None:
            for body, link in r.arm.contact_bodies():
                if body in particles or body not in names:
                    continue
                if link in fingers and body in graspable:
                    continue   # fingers on something they may grasp: not a collision
                if link in base_links and body == r.world.table:
                    continue   # the base stands on the table
                key = (link, body)
                if key not in monitor._seen:
                    monitor._seen.add(key)
                    monitor.collisions.append(Collision(r.time, names_of_links.get(link, str(link)), names[body]))

        robot.add_step_callback(check)
        return monitor

    @property
    def collided(self) -> bool:
        return bool(self.collisions)
