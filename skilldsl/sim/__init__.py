"""The simulated cell: PyBullet world, xArm6 with gripper, objects and scenes, safety, scoring.

``PyBulletRobot`` (in :mod:`skilldsl.sim.robot`) implements :class:`skilldsl.robot.Robot` on it. Submodules
are imported on demand so that ``import skilldsl.sim`` stays cheap.
"""

__all__ = ["PyBulletRobot", "RobotConfig"]


def __getattr__(name: str):
    if name in __all__:
        from skilldsl.sim import robot

        return getattr(robot, name)
    raise AttributeError(f"module 'skilldsl.sim' has no attribute {name!r}")
