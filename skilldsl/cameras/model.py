"""A camera as perception needs it: the pinhole intrinsics and lens distortion of one image size.

The camera file (YAML, ``skilldsl/schema/camera.schema.json``, docs/real-cell.md) is what
``skilldsl calibrate camera`` writes and what ``skilldsl perceive --camera`` and a real arm's wrist camera
read::

    name: wrist D435 colour
    image: {width: 640, height: 480}
    intrinsics: {fx: 615.2, fy: 615.0, cx: 319.4, cy: 241.1}    # [px]
    distortion: [0.11, -0.23, 0.0004, -0.0002, 0.09]           # OpenCV's k1, k2, p1, p2, k3
    calibration: {board: "charuco:7x5,0.04,0.03", views: 18, reprojection_error_px: 0.21}

Pixel (0, 0) is the centre of the top-left pixel (OpenCV's convention, as in :mod:`skilldsl.sim.camera`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from skilldsl.errors import UserError


@dataclass(frozen=True)
class CameraModel:
    """Intrinsics of a ``width`` x ``height`` camera [px] and its distortion coefficients (OpenCV order).

    ``calibration`` is what the calibration measured (board, views, RMS reprojection error), informative.
    """

    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float
    distortion: tuple[float, ...] = ()
    name: str = ""
    calibration: dict = field(default_factory=dict)
    source: str | None = None      # the camera file it was read from

    @classmethod
    def from_matrix(cls, width: int, height: int, matrix, distortion=(), **extra) -> CameraModel:
        """The model of a 3x3 pinhole ``matrix`` K and OpenCV ``distortion`` coefficients."""
        K = np.asarray(matrix, dtype=float)
        return cls(int(width), int(height), float(K[0, 0]), float(K[1, 1]), float(K[0, 2]), float(K[1, 2]),
                   tuple(float(v) for v in np.ravel(distortion)), **extra)

    @property
    def matrix(self) -> np.ndarray:
        """3x3 pinhole matrix K [px]."""
        return np.array([[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]])

    @property
    def distortion_array(self) -> np.ndarray | None:
        """The coefficients as OpenCV takes them, or None for an ideal lens."""
        return np.asarray(self.distortion, dtype=float) if any(self.distortion) else None

    def check_image(self, image: np.ndarray, where: str) -> None:
        """Refuse an image of another size than the one the intrinsics hold for."""
        height, width = image.shape[:2]
        if (width, height) != (self.width, self.height):
            raise UserError(f"image is {width}x{height} px but the camera file {self.source or ''} is for "
                            f"{self.width}x{self.height} px: calibrate at the size the camera streams", where)

    def to_data(self) -> dict:
        """The camera file's document."""
        data: dict = {"name": self.name} if self.name else {}
        data["image"] = {"width": self.width, "height": self.height}
        data["intrinsics"] = {key: round(getattr(self, key), 4) for key in ("fx", "fy", "cx", "cy")}
        if self.distortion:
            data["distortion"] = [round(v, 6) for v in self.distortion]
        if self.calibration:
            data["calibration"] = dict(self.calibration)
        return data


def load_camera(path: str | Path) -> CameraModel:
    """The camera file ``path``, checked against its schema (errors located at the line)."""
    from skilldsl.files.datafile import load_checked

    data, _ = load_checked(path, "camera", "camera")
    image, intrinsics = data["image"], data["intrinsics"]
    return CameraModel(int(image["width"]), int(image["height"]),
                       *(float(intrinsics[key]) for key in ("fx", "fy", "cx", "cy")),
                       distortion=tuple(float(v) for v in data.get("distortion") or ()), name=data.get("name", ""),
                       calibration=dict(data.get("calibration") or {}), source=str(path))


def write_camera(model: CameraModel, path: str | Path, inputs=()) -> Path:
    """Write ``model`` as a camera file at ``path`` (checked first; never over one of ``inputs``)."""
    import yaml

    from skilldsl.files.outputs import check_output, write_atomic

    output = check_output(path, inputs)
    header = "# yaml-language-server: $schema=https://skilldsl.dev/schema/camera.schema.json\n"
    write_atomic(output, header + yaml.safe_dump(model.to_data(), sort_keys=False, default_flow_style=None))
    return output
