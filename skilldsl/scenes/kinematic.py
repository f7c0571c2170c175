"""A scene for the kinematic robot: every tag of a :class:`~skilldsl.scenes.spec.SceneSpec` as a marker pose.

The kinematic robot has no bodies, only markers. Each tagged object becomes a marker where the PyBullet
cell draws its tag (the same faces, :func:`skilldsl.scenes.shapes.default_tag_face`, lifted by
:data:`~skilldsl.scenes.shapes.TAG_LIFT_M`), so perception in the cell and the dry run agree on where the
tags are. A graspable object's marker is carried when the gripper closes with the TCP near its grasp point:
on the object's vertical axis at :data:`GRASP_HEIGHT` of its height, which is where the study's PICK puts
the TCP on a container. Spots and free markers are markers too (a free marker keeps its own options). The
scene's ``start`` pose is where the robot starts; tools, patches and scattered parts have no tags: a dry run
does not see them.
"""

from __future__ import annotations

import numpy as np

from skilldsl.geometry import Pose
from skilldsl.scenes.shapes import CONTAINER_SHAPES, TAG_LIFT_M, BoxShape, default_tag_face
from skilldsl.scenes.spec import ObjectSpec, SceneSpec

#: Where a graspable object is grasped, as a fraction of its height on its vertical axis.
GRASP_HEIGHT = 0.6


def kinematic_scene(spec: SceneSpec) -> dict:
    """The kinematic robot's scene (a dict of its options and ``markers`` by id) of ``spec``."""
    markers = {}
    for o in spec.objects:
        face = default_tag_face(o)
        if o.marker_id is None or face is None:
            continue
        local = face.translated([0.0, 0.0, TAG_LIFT_M])
        entry = _pose_entry(o.pose() * local)
        if o.is_graspable():
            axis_point = np.array([0.0, 0.0, GRASP_HEIGHT * _height(o, face)])
            entry.update(graspable=True, grasp_point=local.rotation.inv().apply(axis_point - local.position).tolist())
        markers[o.marker_id] = entry
    for s in spec.spots:
        markers[s.marker_id] = _pose_entry(s.pose().translated([0.0, 0.0, TAG_LIFT_M]))
    for m in spec.markers:
        entry = _pose_entry(m.pose())
        entry.update(visible=m.visible, graspable=m.graspable)
        if m.width is not None:
            entry["width"] = m.width
        if m.grasp_point is not None:
            entry["grasp_point"] = list(m.grasp_point)
        markers[m.marker_id] = entry
    start = {} if spec.start is None else {"start": _pose_entry(spec.start.pose())}
    return {**spec.kinematic, **start, "markers": markers}


def _pose_entry(pose: Pose) -> dict:
    return {"position": pose.position.tolist(), "quaternion": pose.quaternion.tolist()}


def _height(o: ObjectSpec, face: Pose) -> float:
    """The object's height [m]; for a file object the height of its tag."""
    if o.kind in CONTAINER_SHAPES:
        return CONTAINER_SHAPES[o.kind].height
    if o.kind == "box":
        return BoxShape().size[2]
    if o.kind == "block":
        return o.size[2]
    if o.kind in ("cylinder", "ring"):
        return o.height
    return float(face.position[2])
