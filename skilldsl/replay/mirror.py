"""A second PyBullet cell that shows the recorded cell's state without touching it.

Filming the cell needs the tags drawn where their objects are, and moving a tag's quad in the recorded
client (even one without a collision shape) changes how the run ends: a POUR_DRINK episode finished a tick
earlier when the overview camera did it. So the camera films a mirror instead: a cell built from the same
scene, seed and settings (hence with the same bodies under the same ids), into which :meth:`SceneMirror.sync`
copies every body's base pose and joint angles, read from the recorded client with queries that compute
nothing there. The scene describes every body of a cell (its objects, tool, patches and scattered parts), so a
second build from it has them all, under the same ids.
"""

from __future__ import annotations

from skilldsl.sim.markers import sync_markers


class SceneMirror:
    """A copy of ``robot``'s cell (a :class:`~skilldsl.sim.PyBulletRobot`) for rendering: ``build()`` makes
    it (default: a cell of the robot's scene, seed and settings)."""

    def __init__(self, robot, build=None) -> None:
        from skilldsl.sim import PyBulletRobot

        self.source = robot.world
        self.robot = build() if build is not None else PyBulletRobot(robot.scene.spec, seed=robot.seed,
                                                                        config=robot.config, arm=robot.description)
        self.world = self.robot.world
        self.markers = list(self.robot.scene.markers.values())

    def sync(self) -> None:
        """Copy every body's pose and joints from the recorded world, then put the tags on their objects."""
        self.world.copy_state_from(self.source)
        sync_markers(self.markers)

    def close(self) -> None:
        self.robot.close()
