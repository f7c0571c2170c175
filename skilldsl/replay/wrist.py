"""The wrist camera's images at each observation, saved as JPEG with the tags perception found drawn around.

Perception averages the tags over the frames of one observation; the first frame is kept, with the tags a
detector of the same settings finds in it (detection is deterministic, so these are the detections the
robot's perception made from that image): outline, id and the estimated marker axes.
"""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from skilldsl.perception.aruco import MarkerDetector
from skilldsl.replay.recording import WRIST
from skilldsl.robot.base import CameraFrame, MarkerObservation


class WristImages:
    """Writes ``folder/NNNN.jpg`` per observation and keeps an index of them (time, file, tags seen)."""

    def __init__(self, folder: str | Path, detector: MarkerDetector, clock) -> None:
        self.folder = Path(folder)
        self.detector = detector
        self.clock = clock  # run time [s] of "now"
        self.index: list[dict] = []

    def __call__(self, frames: list[CameraFrame], markers: dict[int, MarkerObservation]) -> None:
        if not frames:
            return
        self.folder.mkdir(parents=True, exist_ok=True)
        image = annotate(frames[0], self.detector)
        name = f"{len(self.index):04d}.jpg"
        cv2.imwrite(str(self.folder / name), cv2.cvtColor(image, cv2.COLOR_RGB2BGR),
                    [cv2.IMWRITE_JPEG_QUALITY, 85])
        self.index.append({"t": round(self.clock(), 6), "file": f"{WRIST}/{name}", "markers": sorted(markers)})


#: the drawings keep out of each tag and its white quiet zone (the quad this many times the black square's size
#: about its centre) and the outline runs just outside, so that the images stay valid input of perception
#: (``skilldsl perceive`` reads a recording's wrist images as a real camera's)
KEEP_CLEAR, OUTLINE = 1.45, 1.6


def annotate(frame: CameraFrame, detector: MarkerDetector) -> np.ndarray:
    """A copy of the frame's RGB image with every detected tag outlined, labelled and its axes drawn around it
    (never over the tag: see :data:`KEEP_CLEAR`)."""
    original = np.asarray(frame.rgb, dtype=np.uint8)
    image = np.array(original, copy=True)
    intrinsics = np.asarray(frame.intrinsics, dtype=float)
    clear = np.zeros(image.shape[:2], np.uint8)
    for detection in detector.detect(frame):
        centre = detection.corners.mean(axis=0)
        outline = np.round(centre + OUTLINE * (detection.corners - centre)).astype(np.int32)
        cv2.polylines(image, [outline], True, (0, 255, 0), 2, cv2.LINE_AA)
        corner = (int(outline[:, 0].min()), int(outline[:, 1].min()) - 6)
        for colour, thickness in (((0, 0, 0), 3), ((0, 255, 0), 1)):  # a dark rim keeps it legible
            cv2.putText(image, f"id {detection.marker_id}", corner, cv2.FONT_HERSHEY_SIMPLEX, 0.5, colour,
                        thickness, cv2.LINE_AA)
        rotation = cv2.Rodrigues(detection.pose_camera.rotation.as_matrix())[0]
        cv2.drawFrameAxes(image, intrinsics, None, rotation, detection.pose_camera.position,
                          detector.size_of(detection.marker_id) * 1.2, 2)
        keep = np.round(centre + KEEP_CLEAR * (detection.corners - centre)).astype(np.int32)
        cv2.fillConvexPoly(clear, keep, 1)
    image[clear > 0] = original[clear > 0]
    return image
