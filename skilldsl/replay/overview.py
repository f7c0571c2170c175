"""A fixed camera that films the whole simulated cell for the run's video (not a sensor of the robot).

It looks at the table from the front right, high enough to keep the arm in the picture at its home pose,
and films a :class:`~skilldsl.replay.mirror.SceneMirror` of the cell, never the recorded client itself.
"""

from __future__ import annotations

import numpy as np

from skilldsl.replay.mirror import SceneMirror
from skilldsl.sim.camera import FixedCamera

#: where the camera is and what it looks at [m], in the world (= robot base) frame
DEFAULT_EYE = (1.25, -0.95, 0.95)
DEFAULT_TARGET = (0.3, 0.0, 0.22)
#: image size [px]: multiples of 16 keep H.264 from padding the frames
DEFAULT_SIZE = (512, 288)


class OverviewCamera:
    """Renders RGB images (H, W, 3) of ``robot``'s cell (a PyBulletRobot) from a fixed viewpoint
    (:class:`~skilldsl.sim.camera.FixedCamera`); ``mirror`` builds the copy it films (see
    :class:`~skilldsl.replay.mirror.SceneMirror`)."""

    def __init__(self, robot, size: tuple[int, int] = DEFAULT_SIZE, eye=DEFAULT_EYE, target=DEFAULT_TARGET,
                 fov_deg: float = 45.0, mirror=None) -> None:
        self.mirror = SceneMirror(robot, mirror)
        self.camera = FixedCamera(self.mirror.world, size, eye, target, fov_deg)
        self.width, self.height = size

    def render(self) -> np.ndarray:
        """The cell as it is now."""
        self.mirror.sync()
        return self.camera.render()

    def close(self) -> None:
        self.mirror.close()
