"""The wiping plan: parallel rows from the task's start point, end point and row spacing.

Row ``i`` runs from ``start + i * spacing * lateral`` to ``end + i * spacing * lateral`` on the table plane,
with ``direction = (end - start) / |end - start|`` (the wiping direction) and ``lateral`` the horizontal unit
vector to its left (z x direction). The tool's long bar lies across the direction: the TCP's x axis points
along ``direction`` and its z axis down into the table. The target zone is the strip of the table beyond
the end line (``(p - end) . direction >= zone_margin``), where swept parts are left.

Poses are TCP poses (see :mod:`skilldsl.wiping.tool` for the pad offset); positions in the base frame [m].
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from skilldsl.geometry import Pose
from skilldsl.wiping.tool import pad_to_tcp

#: pad height [m] above the table where a wipe starts (skill 1's goal) and where skill 2 lifts it to
APPROACH_HEIGHT = 0.01
LEAVE_HEIGHT = 0.06


def tool_orientation(direction: np.ndarray) -> np.ndarray:
    """Quaternion (xyzw) of a downward-pointing tool whose x axis is the horizontal ``direction``."""
    x = np.array([direction[0], direction[1], 0.0])
    x /= np.linalg.norm(x)
    z = np.array([0.0, 0.0, -1.0])
    y = np.cross(z, x)
    return Rotation.from_matrix(np.column_stack([x, y, z])).as_quat()


@dataclass(frozen=True)
class WipePlan:
    """Rows of a wiping task: ``start`` and ``end`` (x, y) [m] of row 0, ``rows`` and their ``spacing`` [m]."""

    start: tuple[float, float]
    end: tuple[float, float]
    rows: int = 3
    spacing: float = 0.08
    zone_margin: float = 0.0
    offsets: tuple[float, ...] | None = None    # lateral offsets [m] of the rows (default: i * spacing)

    def __post_init__(self) -> None:
        if self.rows < 1:
            raise ValueError(f"rows must be at least 1, got {self.rows}")
        if np.hypot(self.end[0] - self.start[0], self.end[1] - self.start[1]) < 0.05:
            raise ValueError("start and end of a row must be at least 5 cm apart")

    @property
    def direction(self) -> np.ndarray:
        d = np.subtract(self.end, self.start)
        return np.array([*d / np.linalg.norm(d), 0.0])

    @property
    def lateral(self) -> np.ndarray:
        return np.cross([0.0, 0.0, 1.0], self.direction)

    @property
    def orientation(self) -> np.ndarray:
        return tool_orientation(self.direction)

    def row_points(self, row: int) -> tuple[np.ndarray, np.ndarray]:
        """(start, end) of row ``row`` on the table plane (z = 0) [m]."""
        offset = self.offsets[row % len(self.offsets)] if self.offsets else (row % self.rows) * self.spacing
        shift = offset * self.lateral
        return np.array([*self.start, 0.0]) + shift, np.array([*self.end, 0.0]) + shift

    def pad_pose(self, point: np.ndarray, height: float = 0.0) -> Pose:
        """TCP pose that puts the pad at ``point`` raised by ``height`` [m]."""
        return pad_to_tcp(Pose(np.asarray(point, dtype=float) + [0.0, 0.0, height], self.orientation))

    def approach(self, row: int) -> Pose:
        """Skill 1's goal for ``row``: the pad just above its start."""
        return self.pad_pose(self.row_points(row)[0], APPROACH_HEIGHT)

    def leave(self, row: int) -> Pose:
        """Skill 2's goal after ``row``: lifted off above its end, a little back from the swept parts."""
        end = self.row_points(row)[1] - 0.02 * self.direction
        return self.pad_pose(end, LEAVE_HEIGHT)

    def area_centre(self, zone_depth: float = 0.12) -> np.ndarray:
        """Centre [m] (table plane) of the rows' band together with the target zone."""
        laterals = [(self.row_points(k)[0][:2] - np.asarray(self.start)) @ self.lateral[:2] for k in range(self.rows)]
        middle = np.asarray(self.start) + (min(laterals) + max(laterals)) / 2 * self.lateral[:2]
        length = float(np.linalg.norm(np.subtract(self.end, self.start)))
        return np.array([*middle, 0.0]) + (length + zone_depth) / 2 * self.direction

    def lookout(self, height: float = 0.48, hand_eye: Pose | None = None, aim_ahead: float = 0.08) -> Pose:
        """Where the wrist camera sees the rows' band and the zone: TCP ``height`` [m] up, placed so that the
        optical axis of a camera at ``hand_eye`` (camera frame in the TCP frame, OpenCV: z forward) meets the
        table ``aim_ahead`` [m] past the rows' start (mid-band; without ``hand_eye``: the TCP over that
        point). The wiper hides a strip of the image on the camera's -x side (behind the aim point along the
        rows); aiming near the start keeps that strip off the area (measured: tests/wiping/test_perception.py)."""
        aim = self.area_centre()
        aim = aim - ((aim[:2] - np.asarray(self.start)) @ self.direction[:2] - aim_ahead) * self.direction
        tcp = Pose(aim + [0.0, 0.0, height], self.orientation)
        if hand_eye is None:
            return tcp
        camera = tcp * hand_eye
        axis = camera.rotation.apply([0.0, 0.0, 1.0])
        if axis[2] > -1e-3:
            return tcp
        hit = camera.position + axis * (-camera.position[2] / axis[2])
        return tcp.translated([aim[0] - hit[0], aim[1] - hit[1], 0.0], frame="world")

    def covering(self, points: np.ndarray, clearance: float = 0.04) -> WipePlan:
        """The plan of a further pass over parts left at ``points`` (N, 2|3): rows through them (as many as
        this plan has, nearest first, a repeated last row filling up) starting behind the rearmost one.
        Unchanged for no points."""
        if len(points) == 0:
            return self
        start = np.asarray(self.start)
        lateral = np.sort((np.atleast_2d(points)[:, :2] - start) @ self.lateral[:2])
        rows: list[float] = []
        for offset in lateral:
            if not rows or offset - rows[-1] > 0.5 * self.spacing:
                rows.append(float(offset))
        rows = (rows + [rows[-1]] * self.rows)[: self.rows]
        plan = WipePlan(self.start, self.end, self.rows, self.spacing, self.zone_margin, tuple(rows))
        return plan.starting_behind(points, clearance)

    def starting_behind(self, points: np.ndarray, clearance: float = 0.04) -> WipePlan:
        """This plan with its rows starting ``clearance`` [m] behind the rearmost of ``points`` (N, 2|3) if
        any lies behind the start line (parts left behind by a pass); otherwise unchanged."""
        if len(points) == 0:
            return self
        behind = float(np.min((np.atleast_2d(points)[:, :2] - np.asarray(self.start)) @ self.direction[:2]))
        if behind >= clearance:
            return self
        shift = (behind - clearance) * self.direction[:2]
        start = tuple(float(v) for v in np.asarray(self.start) + shift)
        end = tuple(float(v) for v in np.asarray(self.end))
        return WipePlan(start, end, self.rows, self.spacing, self.zone_margin, self.offsets)

    def along(self, xy: np.ndarray) -> np.ndarray:
        """Signed distance [m] of points (N, 2|3) beyond the end line, along the direction."""
        points = np.atleast_2d(xy)[:, :2]
        return (points - np.asarray(self.end)) @ self.direction[:2]

    def in_zone(self, xy: np.ndarray) -> np.ndarray:
        """Whether points (N, 2|3) lie in the target zone."""
        return self.along(xy) >= self.zone_margin
