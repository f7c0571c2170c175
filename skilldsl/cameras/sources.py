"""Where a camera's images come from: one interface, four kinds.

    source = open_source("0", model)              # an OpenCV device (a USB or RealSense colour camera)
    source = open_source("rtsp://cam/stream", model)   # a stream URL OpenCV's FFmpeg reads
    source = open_source("run/overview.mp4", model)    # a video file, frame by frame
    source = open_source("shots/", model)         # a folder of images (a recording's wrist/ folder too)
    source = RobotCamera(robot)                   # a robot's own camera: the simulated wrist camera
    for shot in source:                           # Shot(label, frame): a CameraFrame in the camera frame
        ...

Every kind gives :class:`~skilldsl.robot.base.CameraFrame` objects carrying the camera file's intrinsics and
distortion, the image in RGB, no depth (a colour camera; the simulated camera gives its depth) and the
identity pose, i.e. what perception finds is in the camera frame, until the caller (a robot that knows where
its camera is) puts the frame's ``camera_pose``. Files end; a device or stream goes on until closed. A live
device is read by a background thread that keeps only the newest image, so that a robot that looks every few
seconds sees now, not the oldest image of OpenCV's buffer.
"""

from __future__ import annotations

import abc
import threading
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from skilldsl.cameras.model import CameraModel
from skilldsl.errors import UserError
from skilldsl.geometry import Pose
from skilldsl.robot.base import CameraFrame, Robot

#: image files an image folder holds, read in name order
IMAGE_SUFFIXES = (".jpg", ".jpeg", ".png", ".bmp", ".tif", ".tiff")
#: the manifest that makes a folder a recording (skilldsl.replay.recording; its wrist images are in wrist/)
RECORDING_MANIFEST, RECORDING_WRIST = "recording.json", "wrist"


@dataclass(frozen=True)
class Shot:
    """One image of a source: ``label`` names it (a file name, a frame number), ``frame`` carries it."""

    label: str
    frame: CameraFrame


class CameraSource(abc.ABC):
    """A camera: :meth:`grab` gives the next image, None once a finite source has no more."""

    #: what the source is, for messages ("device 0", "video run/overview.mp4")
    description: str = ""

    @abc.abstractmethod
    def grab(self) -> Shot | None:
        """The next image (a live camera: the newest one), or None at the end of a file or folder."""

    def close(self) -> None:  # noqa: B027 - optional hook, a no-op by default
        """Release the device or file."""

    def __iter__(self) -> Iterator[Shot]:
        while (shot := self.grab()) is not None:
            yield shot

    def __enter__(self) -> CameraSource:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def frame_of(rgb: np.ndarray, model: CameraModel, time_s: float = 0.0, where: str = "") -> CameraFrame:
    """An RGB image of the camera ``model`` as a frame in the camera frame (identity pose, no depth)."""
    model.check_image(rgb, where)
    return CameraFrame(rgb=np.ascontiguousarray(rgb), depth=None, intrinsics=model.matrix,
                       camera_pose=Pose(np.zeros(3)), time=float(time_s), distortion=model.distortion_array)


class ImageFolder(CameraSource):
    """The images of ``folder`` (``IMAGE_SUFFIXES``) in name order; unreadable files are errors."""

    def __init__(self, folder: str | Path, model: CameraModel) -> None:
        self.folder, self.model = Path(folder), model
        self.files = sorted(p for p in self.folder.iterdir() if p.suffix.lower() in IMAGE_SUFFIXES and p.is_file())
        if not self.files:
            raise UserError(f"holds no images ({', '.join(IMAGE_SUFFIXES)})", str(self.folder))
        self.description = f"image folder {self.folder}"
        self._next = 0

    def grab(self) -> Shot | None:
        if self._next >= len(self.files):
            return None
        path = self.files[self._next]
        self._next += 1
        return Shot(path.name, frame_of(read_rgb(path), self.model, where=str(path)))


def read_rgb(path: Path) -> np.ndarray:
    """An image file as RGB uint8 (H, W, 3); a file OpenCV cannot decode is a :class:`UserError`."""
    from skilldsl.files.inputs import read_regular_file
    from skilldsl.files.limits import MAX_IMAGE_BYTES

    try:
        data = np.frombuffer(read_regular_file(path, MAX_IMAGE_BYTES), np.uint8)
    except OSError as error:
        raise UserError(f"cannot read image: {error.strerror or error}", str(path)) from None
    image = cv2.imdecode(data, cv2.IMREAD_COLOR)
    if image is None:
        raise UserError("not an image OpenCV can read", str(path))
    return cv2.cvtColor(image, cv2.COLOR_BGR2RGB)


class VideoFile(CameraSource):
    """The frames of a video file in order, each timed by its position in the video [s]."""

    def __init__(self, path: str | Path, model: CameraModel) -> None:
        self.path, self.model = Path(path), model
        self.description = f"video {self.path}"
        self._capture = cv2.VideoCapture(str(self.path))
        if not self._capture.isOpened():
            raise UserError("not a video OpenCV can read", str(self.path))
        self._index = 0

    def grab(self) -> Shot | None:
        ok, bgr = self._capture.read()
        if not ok:
            return None
        time_s = self._capture.get(cv2.CAP_PROP_POS_MSEC) / 1000.0
        shot = Shot(f"frame {self._index:05d}", frame_of(cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB), self.model, time_s,
                                                         f"{self.path} frame {self._index}"))
        self._index += 1
        return shot

    def close(self) -> None:
        self._capture.release()


class LiveCamera(CameraSource):
    """An OpenCV device (an index) or stream (a URL), read continuously by a background thread; :meth:`grab`
    returns the newest image not given before, waiting up to ``timeout_s`` for one.

    The device is asked for the camera file's image size; a device that streams another size is refused at
    the first image (the intrinsics would not hold).
    """

    def __init__(self, address: int | str, model: CameraModel, timeout_s: float = 5.0) -> None:
        self.address, self.model, self.timeout_s = address, model, float(timeout_s)
        self.description = f"device {address}" if isinstance(address, int) else f"stream {address}"
        self._capture = cv2.VideoCapture(address)
        if not self._capture.isOpened():
            raise UserError(f"cannot open the camera {self.description}", str(address))
        self._capture.set(cv2.CAP_PROP_FRAME_WIDTH, model.width)
        self._capture.set(cv2.CAP_PROP_FRAME_HEIGHT, model.height)
        self._latest: tuple[int, float, np.ndarray] | None = None
        self._given = -1
        self._ready = threading.Condition()
        self._running = True
        self._start = time.monotonic()
        self._thread = threading.Thread(target=self._read_forever, name=f"camera {address}", daemon=True)
        self._thread.start()

    def _read_forever(self) -> None:
        count = 0
        while self._running:
            ok, bgr = self._capture.read()
            if not ok:
                break
            with self._ready:
                self._latest = (count, time.monotonic() - self._start, bgr)
                self._ready.notify_all()
            count += 1
        with self._ready:
            self._running = False
            self._ready.notify_all()

    def grab(self) -> Shot | None:
        with self._ready:
            fresh = self._ready.wait_for(lambda: not self._running or (self._latest and self._latest[0] > self._given),
                                         self.timeout_s)
            if not fresh or self._latest is None or self._latest[0] <= self._given:
                raise UserError(f"the camera {self.description} gave no image for {self.timeout_s:g} s")
            index, time_s, bgr = self._latest
            self._given = index
        rgb = cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)
        return Shot(f"frame {index:05d}", frame_of(rgb, self.model, time_s, self.description))

    def close(self) -> None:
        self._running = False
        self._thread.join(timeout=2.0)
        self._capture.release()


class RobotCamera(CameraSource):
    """A robot's own camera (the simulated wrist camera of :class:`skilldsl.sim.PyBulletRobot`): its frames
    carry the robot's intrinsics, depth and camera pose in the base frame. Endless, like a device."""

    def __init__(self, robot: Robot) -> None:
        if robot.camera_frame() is None:
            raise UserError(f"the {type(robot).__name__} has no camera")
        self.robot = robot
        self.description = "the simulated wrist camera"
        self._index = 0

    def grab(self) -> Shot:
        frame = self.robot.camera_frame()
        shot = Shot(f"frame {self._index:05d}", frame)
        self._index += 1
        return shot


def open_source(text: str, model: CameraModel) -> CameraSource:
    """The source ``text`` names: a device index (``0``), a stream URL (``rtsp://...``), a folder of images
    (a recording's folder: its ``wrist/`` images) or a video file."""
    if text.isdigit():
        return LiveCamera(int(text), model)
    if "://" in text:
        return LiveCamera(text, model)
    path = Path(text)
    if path.is_dir():
        if (path / RECORDING_MANIFEST).is_file():
            path = path / RECORDING_WRIST
            if not path.is_dir():
                raise UserError("a recording without wrist images (recorded on a robot without a camera)", text)
        return ImageFolder(path, model)
    if path.is_file():
        if path.suffix.lower() in IMAGE_SUFFIXES:
            raise UserError("a single image: give the folder it is in", text)
        return VideoFile(path, model)
    raise UserError("no such camera source: not a device number, a stream URL, a folder or a video file", text)
