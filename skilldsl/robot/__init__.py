"""Robots a task can run on."""

from skilldsl.robot.base import (
    CameraFrame,
    MarkerObservation,
    MotionRefused,
    MotionState,
    MotionStatus,
    Robot,
)

__all__ = ["CameraFrame", "MarkerObservation", "MotionRefused", "MotionState", "MotionStatus", "Robot"]
