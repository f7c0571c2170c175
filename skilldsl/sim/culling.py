"""Links the wrist camera cannot see, left out of its image: view-frustum culling for TinyRenderer.

TinyRenderer transforms and clips every triangle of every visual shape whatever the camera looks at. From the
wrist only the gripper is in view, so the xArm6's other links are work for nothing (about 10% of a wrist image's
render time; the gripper's own meshes, in view, are most of the rest). :class:`FrustumCulling` gives each link of a body
the vertices of its visual shapes' convex hulls (from the mesh files, once) and hides the links whose hull
vertices all lie beyond one plane of the view frustum while an image is rendered (PyBullet skips a visual
shape whose colour has alpha 0), then shows them again. A hidden link has no pixel in the image, so the image
is the same to the bit (tests/sim/test_sim_culling.py renders both ways).

The test is exact for the hull, and so conservative for the mesh inside it. The points are placed both at
the link's frame and at its centre-of-mass frame (PyBullet reports visual offsets against one of them) and a
link counts as out of view only if it is both ways. A link with a visual shape whose extent is unknown (a mesh
format other than STL and OBJ, or a file that cannot be read) is never hidden, nor is one whose visual shapes
differ in colour (one colour is set per link); a hidden link gets back the colour it had just before.
"""

from __future__ import annotations

import contextlib
import struct
from functools import cache
from pathlib import Path

import numpy as np
import pybullet as p

from skilldsl.geometry import Pose

#: pixels added around the image's edges to the frustum (rasterisation reaches half a pixel beyond them)
_EDGE_PX = 2.0


def mesh_vertices(path: str) -> np.ndarray | None:
    """Vertices (N, 3) of an STL (binary or ASCII) or OBJ mesh file in its own units; None for another format."""
    suffix = Path(path).suffix.lower()
    if suffix == ".stl":
        return _stl_vertices(path)
    if suffix == ".obj":
        return _obj_vertices(path)
    return None


def _stl_vertices(path: str) -> np.ndarray:
    data = Path(path).read_bytes()
    if len(data) >= 84:
        count = struct.unpack("<I", data[80:84])[0]
        if len(data) == 84 + 50 * count:
            records = np.frombuffer(data, dtype=[("normal", "<f4", 3), ("corners", "<f4", (3, 3)), ("pad", "<u2")],
                                    count=count, offset=84)
            return records["corners"].reshape(-1, 3).astype(float)
    words = [line.split() for line in data.decode("ascii", errors="replace").splitlines()]
    return np.array([[float(v) for v in w[1:4]] for w in words if len(w) == 4 and w[0] == "vertex"], dtype=float)


def _obj_vertices(path: str) -> np.ndarray:
    lines = Path(path).read_text(errors="replace").splitlines()
    return np.array([[float(v) for v in line.split()[1:4]] for line in lines if line.startswith("v ")], dtype=float)


@cache
def _mesh_hull(path: str, scale: tuple[float, float, float]) -> np.ndarray | None:
    """The scaled mesh's convex-hull vertices (K, 3) in its own frame (every triangle lies inside their hull);
    None when the mesh cannot be read."""
    from scipy.spatial import ConvexHull, QhullError

    try:
        vertices = mesh_vertices(path)
    except (OSError, ValueError):
        return None
    if vertices is None or len(vertices) == 0:
        return None
    vertices = _distinct_rows(vertices) * scale
    try:
        return vertices[ConvexHull(vertices).vertices]
    except (QhullError, ValueError):     # flat or degenerate: every vertex is an extreme point candidate
        return vertices


def _distinct_rows(points: np.ndarray) -> np.ndarray:
    """The distinct rows of ``points`` in lexicographic order, as ``np.unique(points, axis=0)`` gives them, four
    times faster (an STL file repeats each vertex in about six triangles: the xArm6's and its gripper's 300,000
    vertices take 0.05 s instead of 0.18 s, paid once a process at its first wrist image)."""
    ordered = points[np.lexsort(points.T[::-1])]
    first = np.ones(len(ordered), dtype=bool)
    first[1:] = np.any(ordered[1:] != ordered[:-1], axis=1)
    return ordered[first]


def _shape_points(shape) -> np.ndarray | None:
    """Points (K, 3) in the shape's visual frame whose convex hull holds one ``getVisualShapeData`` entry, or
    None if its extent is unknown."""
    geometry, dimensions, filename = shape[2], shape[3], shape[4]
    if geometry == p.GEOM_MESH and filename:
        name = filename.decode() if isinstance(filename, bytes) else str(filename)
        return _mesh_hull(name, tuple(float(v) for v in dimensions))
    if geometry == p.GEOM_BOX:
        half = np.asarray(dimensions[:3], dtype=float) / 2.0
    elif geometry == p.GEOM_SPHERE:
        half = np.full(3, float(dimensions[0]))
    elif geometry in (p.GEOM_CYLINDER, p.GEOM_CAPSULE):
        length, radius = float(dimensions[0]), float(dimensions[1])
        half = np.array([radius, radius, length / 2.0 + (radius if geometry == p.GEOM_CAPSULE else 0.0)])
    else:
        return None
    return np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]) * half


def _placed(shape, points: np.ndarray) -> np.ndarray:
    """``points`` of a shape moved to its visual frame's place in the link."""
    offset = Pose(shape[5], shape[6])
    return _transformed(offset, points)


class FrustumCulling:
    """Hides the links of ``bodies`` (PyBullet ids in ``client``) that a camera cannot see, for one render."""

    def __init__(self, client: int, bodies: list[int]) -> None:
        self.client = client
        self._links: list[tuple[int, int, np.ndarray]] = []      # (body, link, hull points in the link)
        for body in bodies:
            self._links += self._cullable_links(body)

    def _cullable_links(self, body: int) -> list[tuple[int, int, np.ndarray]]:
        links = []
        for link, shapes in sorted(self._shapes(body).items()):
            points = [_shape_points(shape) for shape in shapes]
            if any(x is None for x in points):
                continue
            links.append((body, link, np.vstack([_placed(shape, x) for shape, x in zip(shapes, points, strict=True)])))
        return links

    def _shapes(self, body: int) -> dict[int, list]:
        """``getVisualShapeData`` of ``body``, by link."""
        by_link: dict[int, list] = {}
        for shape in p.getVisualShapeData(body, physicsClientId=self.client):
            by_link.setdefault(shape[1], []).append(shape)
        return by_link

    def hidden(self, camera_in_world: Pose, tangents: tuple[float, float], near: float, far: float
               ) -> list[tuple[int, int]]:
        """(body, link) of every link wholly outside the frustum of a camera at ``camera_in_world`` (OpenCV
        frame) with half-angle tangents ``tangents`` (horizontal, vertical) and clipping planes ``near``,
        ``far``."""
        world_to_camera = camera_in_world.inverse()
        return [(body, link) for body, link, points in self._links
                if all(_outside(_transformed(world_to_camera * frame, points), tangents, near, far)
                       for frame in self._frames(body, link))]

    def _frames(self, body: int, link: int) -> tuple[Pose, Pose]:
        """The link's frame and its centre-of-mass frame in the world (the visual offsets are given in one of
        them; a link counts as out of view only if it is out of view both ways)."""
        if link < 0:
            com = Pose(*p.getBasePositionAndOrientation(body, physicsClientId=self.client))
            inertial = p.getDynamicsInfo(body, -1, physicsClientId=self.client)
            return com * Pose(inertial[3], inertial[4]).inverse(), com
        state = p.getLinkState(body, link, computeForwardKinematics=True, physicsClientId=self.client)
        return Pose(state[4], state[5]), Pose(state[0], state[1])

    @contextlib.contextmanager
    def out_of_view_hidden(self, camera_in_world: Pose, tangents: tuple[float, float], near: float, far: float):
        """Hide the links out of view (see :meth:`hidden`) for the body of the ``with``, then show them in the
        colours they had. A link whose visual shapes differ in colour stays shown (one colour is set per
        link)."""
        restore = []
        links = self.hidden(camera_in_world, tangents, near, far)
        for body in {body for body, _ in links}:
            shapes = self._shapes(body)
            for link in (link for b, link in links if b == body):
                colours = {tuple(shape[7]) for shape in shapes[link]}
                if len(colours) == 1:
                    restore.append((body, link, list(colours.pop())))
        try:
            for body, link, colour in restore:
                p.changeVisualShape(body, link, rgbaColor=[*colour[:3], 0.0], physicsClientId=self.client)
            yield
        finally:
            for body, link, colour in restore:
                p.changeVisualShape(body, link, rgbaColor=colour, physicsClientId=self.client)


def frustum_tangents(intrinsics: np.ndarray, width: int, height: int) -> tuple[float, float]:
    """Tangents of the largest horizontal and vertical angles off the optical axis an image pixel sees
    (with :data:`_EDGE_PX` of margin)."""
    fx, fy, cx, cy = intrinsics[0, 0], intrinsics[1, 1], intrinsics[0, 2], intrinsics[1, 2]
    return (max(cx, width - cx) + _EDGE_PX) / fx, (max(cy, height - cy) + _EDGE_PX) / fy


def _transformed(pose: Pose, points: np.ndarray) -> np.ndarray:
    matrix = pose.as_matrix()
    return points @ matrix[:3, :3].T + matrix[:3, 3]


def _outside(points: np.ndarray, tangents: tuple[float, float], near: float, far: float) -> bool:
    """All ``points`` (N, 3; camera frame, z forward) lie beyond one plane of the frustum: their convex hull,
    and so any mesh inside it, is out of view."""
    x, y, z = points[:, 0], points[:, 1], points[:, 2]
    tx, ty = tangents
    return bool((z < near).all() or (z > far).all() or (x > tx * z).all() or (x < -tx * z).all()
                or (y > ty * z).all() or (y < -ty * z).all())
