"""A fixed camera that films the whole simulated cell for the run's video (not a sensor of the robot).

It looks at the table from the front right, high enough to keep the arm in the picture at its home pose,
and films a :class:`~skilldsl.replay.mirror.SceneMirror` of the cell, never the recorded client itself.
"""

from __future__ import annotations

import numpy as np
import pybullet as p

from skilldsl.replay.mirror import SceneMirror

#: where the camera is and what it looks at [m], in the world (= robot base) frame
DEFAULT_EYE = (1.25, -0.95, 0.95)
DEFAULT_TARGET = (0.3, 0.0, 0.22)
#: image size [px]: multiples of 16 keep H.264 from padding the frames
DEFAULT_SIZE = (512, 288)


class OverviewCamera:
    """Renders RGB images (H, W, 3) of ``robot``'s cell (a PyBulletRobot) from a fixed viewpoint with
    TinyRenderer; ``mirror`` builds the copy it films (see :class:`~skilldsl.replay.mirror.SceneMirror`)."""

    def __init__(self, robot, size: tuple[int, int] = DEFAULT_SIZE, eye=DEFAULT_EYE, target=DEFAULT_TARGET,
                 fov_deg: float = 45.0, mirror=None) -> None:
        self.mirror = SceneMirror(robot, mirror)
        self.width, self.height = size
        self._view = p.computeViewMatrix(list(eye), list(target), [0.0, 0.0, 1.0])
        self._projection = p.computeProjectionMatrixFOV(fov_deg, self.width / self.height, 0.05, 6.0)

    def render(self) -> np.ndarray:
        """The cell as it is now."""
        self.mirror.sync()
        _, _, rgba, _, _ = p.getCameraImage(
            self.width, self.height, viewMatrix=self._view, projectionMatrix=self._projection,
            renderer=p.ER_TINY_RENDERER, shadow=0, lightDirection=[0.4, -0.3, 1.0],
            flags=p.ER_NO_SEGMENTATION_MASK, physicsClientId=self.mirror.client)
        return np.asarray(rgba, dtype=np.uint8).reshape(self.height, self.width, 4)[:, :, :3]

    def close(self) -> None:
        self.mirror.close()
