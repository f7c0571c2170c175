"""A second PyBullet cell that shows the recorded cell's state without touching it.

Filming the cell needs the tags drawn where their objects are, and moving a tag's quad in the recorded
client (even one without a collision shape) changes how the run ends: a POUR_DRINK episode finished a tick
earlier when the overview camera did it. So the camera films a mirror instead: a cell built from the same
scene, seed and settings (hence with the same bodies under the same ids), into which :meth:`SceneMirror.sync`
copies every body's base pose and joint angles, read from the recorded client with queries that compute
nothing there. A cell that adds bodies of its own after the robot's (a tool, parts, a ring) is mirrored by
building it a second time the same way: the ``build`` function its runner passes.
"""

from __future__ import annotations

import pybullet as p

from skilldsl.sim.markers import sync_markers


class SceneMirror:
    """A copy of ``robot``'s cell (a :class:`~skilldsl.sim.PyBulletRobot`) for rendering: ``build()`` makes
    it (default: a cell of the robot's scene, seed and settings)."""

    def __init__(self, robot, build=None) -> None:
        from skilldsl.sim import PyBulletRobot

        self.source = robot.world.client
        self.robot = build() if build is not None else PyBulletRobot(robot.scene.spec, seed=robot.seed,
                                                                        config=robot.config, arm=robot.description)
        self.client = self.robot.world.client
        self.markers = list(self.robot.scene.markers.values())

    def sync(self) -> None:
        """Copy every body's pose and joints from the recorded client, then put the tags on their objects."""
        bodies = min(p.getNumBodies(physicsClientId=self.source), p.getNumBodies(physicsClientId=self.client))
        for index in range(bodies):
            body = p.getBodyUniqueId(index, physicsClientId=self.source)
            position, orientation = p.getBasePositionAndOrientation(body, physicsClientId=self.source)
            p.resetBasePositionAndOrientation(body, position, orientation, physicsClientId=self.client)
            joints = p.getNumJoints(body, physicsClientId=self.source)
            if joints:
                states = p.getJointStates(body, list(range(joints)), physicsClientId=self.source)
                for joint, state in enumerate(states):
                    p.resetJointState(body, joint, state[0], physicsClientId=self.client)
        sync_markers(self.markers)

    def close(self) -> None:
        self.robot.close()
