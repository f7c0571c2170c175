"""Time series of what the robot did: TCP pose, gripper opening and F/T wrench, sampled on its clock.

Sampling must not change the run. The simulated F/T sensor draws noise from its own generator on every
reading, so :func:`quiet_wrench` reads the PyBullet cell's sensor without noise (one more draw would shift
every later reading the controller sees); other robots are asked for ``wrench()``.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from skilldsl.files.inputs import problem, read_text_file
from skilldsl.files.limits import MAX_SERIES_BYTES
from skilldsl.replay.recording import RecordingError
from skilldsl.robot.base import Robot

#: the columns of a series, in order
COLUMNS = ("t", "x", "y", "z", "qx", "qy", "qz", "qw", "gripper", "fx", "fy", "fz", "tx", "ty", "tz")


def quiet_wrench(robot: Robot) -> np.ndarray:
    """The wrist wrench [N, N m] read without touching the sensor's noise generator where it has one (less
    the robot's ``tare``, the zero a cell with a tool takes at rest, as its ``wrench()`` does)."""
    sensor = getattr(robot, "wrench_sensor", None)
    if sensor is not None and hasattr(sensor, "read_noiseless"):
        return sensor.read_noiseless() - getattr(robot, "tare", 0.0)
    return np.asarray(robot.wrench(), dtype=float)


class RobotSeries:
    """Samples of the robot's state, one row of :data:`COLUMNS` per :meth:`sample`."""

    def __init__(self) -> None:
        self.rows: list[list[float]] = []

    def sample(self, robot: Robot, t: float) -> None:
        """Record the state of ``robot`` at run time ``t`` [s]."""
        pose = robot.tcp_pose()
        row = [t, *pose.position, *pose.quaternion, robot.gripper_opening(), *quiet_wrench(robot)]
        self.rows.append([round(float(v), 6) for v in row])

    def __len__(self) -> int:
        return len(self.rows)

    def to_dict(self) -> dict[str, list[float]]:
        """Column name -> values."""
        columns = np.asarray(self.rows, dtype=float).reshape(-1, len(COLUMNS)).T
        return {name: column.tolist() for name, column in zip(COLUMNS, columns, strict=True)}

    def save(self, path: str | Path) -> None:
        Path(path).write_text(json.dumps(self.to_dict()), encoding="utf-8")


def load_series(path: str | Path) -> dict[str, list[float]]:
    """A saved series (column name -> values)."""
    try:
        return json.loads(read_text_file(path, MAX_SERIES_BYTES))
    except OSError as error:
        raise RecordingError(problem(error, "the recording's series"), str(path)) from None
    except ValueError as error:
        raise RecordingError(f"cannot read the recording's series: {error}", str(path)) from None
