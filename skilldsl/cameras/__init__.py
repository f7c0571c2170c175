"""Cameras: the camera file (intrinsics and distortion, :mod:`.model`) and where images come from
(:mod:`.sources`: devices, streams, video files, image folders, a robot's own camera)."""

from skilldsl.cameras.model import CameraModel, load_camera, write_camera
from skilldsl.cameras.sources import CameraSource, Shot, open_source

__all__ = ["CameraModel", "CameraSource", "Shot", "load_camera", "open_source", "write_camera"]
