"""Perception: marker poses estimated from camera images (never from simulator state)."""

from skilldsl.perception.aruco import MarkerDetection, MarkerDetector

__all__ = ["MarkerDetection", "MarkerDetector"]
