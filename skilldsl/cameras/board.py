"""ChArUco calibration boards: the board a user names, its image, and finding it in a camera frame.

A board is written ``charuco:SQUARES_XxSQUARES_Y,SQUARE_M,MARKER_M[,DICTIONARY]``, e.g.
``charuco:7x5,0.04,0.03`` (7 x 5 squares of 40 mm with 30 mm ArUco markers from ``DICT_5X5_100``, a
dictionary apart from the cell's ``DICT_6X6_50`` tags so that a board and the cell's tags never share an id).
Measure the printed squares: the printed size, not the file's, is what calibration needs.

The board frame is OpenCV's: origin at the top-left outer corner of the board as its image is drawn, x along
the squares' rows (right), y down the image, z into the board (away from a camera that sees it). Its inner
chessboard corners are the points calibration uses (:meth:`BoardSpec.opencv_board`); OpenCV numbers them row
by row from the top left.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import cached_property

import cv2
import numpy as np
from scipy.spatial.transform import Rotation

from skilldsl.errors import UserError
from skilldsl.geometry import Pose
from skilldsl.robot.base import CameraFrame

DEFAULT_BOARD_DICTIONARY = "DICT_5X5_100"
_SPEC = re.compile(r"^charuco:(\d+)x(\d+),([0-9.eE+-]+),([0-9.eE+-]+)(?:,(DICT_\w+))?$")


@dataclass(frozen=True)
class BoardSpec:
    """A ChArUco board: ``squares`` (across, down), ``square_m`` and ``marker_m`` sides [m], the dictionary."""

    squares: tuple[int, int]
    square_m: float
    marker_m: float
    dictionary: str = DEFAULT_BOARD_DICTIONARY

    @classmethod
    def parse(cls, text: str) -> BoardSpec:
        """``charuco:7x5,0.04,0.03[,DICT_5X5_100]`` -> the spec; anything else is a :class:`UserError`."""
        match = _SPEC.match(text.strip())
        if match is None:
            raise UserError(f"--board {text!r}: expected charuco:SQUARES_XxSQUARES_Y,SQUARE_M,MARKER_M[,DICTIONARY] "
                            "(e.g. charuco:7x5,0.04,0.03)")
        across, down, square, marker, dictionary = match.groups()
        try:
            spec = cls((int(across), int(down)), float(square), float(marker), dictionary or DEFAULT_BOARD_DICTIONARY)
        except ValueError:
            raise UserError(f"--board {text!r}: the square and marker sides are numbers of metres") from None
        spec.check(text)
        return spec

    def check(self, text: str = "") -> None:
        label = f"--board {text!r}: " if text else ""
        if min(self.squares) < 2 or max(self.squares) < 3:
            raise UserError(f"{label}a ChArUco board needs at least 3 x 2 squares")
        if not 0 < self.marker_m < self.square_m < 10:
            raise UserError(f"{label}need 0 < marker side < square side (metres), got {self.marker_m:g} and "
                            f"{self.square_m:g}")
        try:
            dictionary = cv2.aruco.getPredefinedDictionary(getattr(cv2.aruco, self.dictionary))
        except AttributeError:
            raise UserError(f"{label}unknown ArUco dictionary {self.dictionary!r}") from None
        needed = self.squares[0] * self.squares[1] // 2
        if dictionary.bytesList.shape[0] < needed:
            raise UserError(f"{label}{self.dictionary} has fewer than the {needed} markers the board needs")

    def __str__(self) -> str:
        suffix = "" if self.dictionary == DEFAULT_BOARD_DICTIONARY else f",{self.dictionary}"
        return f"charuco:{self.squares[0]}x{self.squares[1]},{self.square_m:g},{self.marker_m:g}{suffix}"

    @property
    def size_m(self) -> tuple[float, float]:
        """Width and height of the squares' area [m]."""
        return self.squares[0] * self.square_m, self.squares[1] * self.square_m

    @cached_property
    def opencv_board(self) -> cv2.aruco.CharucoBoard:
        dictionary = cv2.aruco.getPredefinedDictionary(getattr(cv2.aruco, self.dictionary))
        return cv2.aruco.CharucoBoard(self.squares, self.square_m, self.marker_m, dictionary)

    @property
    def corner_count(self) -> int:
        return (self.squares[0] - 1) * (self.squares[1] - 1)

    def image(self, pixels_per_square: int = 100, margin_squares: float = 0.0) -> np.ndarray:
        """Greyscale uint8 image of the board to print or to texture, with a white margin around it of
        ``margin_squares`` squares (a detector needs light around the outer markers)."""
        margin = int(round(margin_squares * pixels_per_square))
        width, height = (n * pixels_per_square + 2 * margin for n in self.squares)
        return self.opencv_board.generateImage((width, height), marginSize=margin, borderBits=1)


@dataclass(frozen=True)
class BoardView:
    """The board as one image shows it: chessboard corners ``ids`` (N,), their ``pixels`` (N, 2) and
    ``points`` (N, 3) in the board frame [m]."""

    ids: np.ndarray
    pixels: np.ndarray
    points: np.ndarray
    image_size: tuple[int, int]

    def __len__(self) -> int:
        return len(self.ids)


class BoardDetector:
    """Find a board's chessboard corners in frames (``cv2.aruco.CharucoDetector``) and the board's pose."""

    def __init__(self, spec: BoardSpec) -> None:
        self.spec = spec
        params = cv2.aruco.DetectorParameters()
        params.cornerRefinementMethod = cv2.aruco.CORNER_REFINE_SUBPIX
        self._detector = cv2.aruco.CharucoDetector(spec.opencv_board, cv2.aruco.CharucoParameters(), params)

    def detect(self, rgb: np.ndarray) -> BoardView | None:
        """The corners seen in an RGB (or grey) image, or None with fewer than 6 (no pose from fewer)."""
        gray = cv2.cvtColor(rgb, cv2.COLOR_RGB2GRAY) if rgb.ndim == 3 else rgb
        corners, ids, _, _ = self._detector.detectBoard(gray)
        if ids is None or len(ids) < 6:
            return None
        ids = ids.ravel()
        points = self.spec.opencv_board.getChessboardCorners()[ids]
        return BoardView(ids, corners.reshape(-1, 2).astype(float), np.asarray(points, dtype=float),
                         (gray.shape[1], gray.shape[0]))

    def pose(self, frame: CameraFrame) -> tuple[Pose, BoardView, float] | None:
        """The board's pose in the camera frame from ``frame`` (its intrinsics and distortion), with the view
        and the RMS reprojection error [px]; None when the board is not seen or its corners are collinear."""
        view = self.detect(frame.rgb)
        if view is None or self.spec.opencv_board.checkCharucoCornersCollinear(view.ids.reshape(-1, 1)):
            return None
        K = np.asarray(frame.intrinsics, dtype=float)
        distortion = frame.distortion if frame.distortion is not None else np.zeros(5)
        ok, rvec, tvec = cv2.solvePnP(view.points, view.pixels, K, distortion, flags=cv2.SOLVEPNP_ITERATIVE)
        if not ok:
            return None
        projected, _ = cv2.projectPoints(view.points, rvec, tvec, K, distortion)
        error = float(np.sqrt(np.mean(np.sum((projected.reshape(-1, 2) - view.pixels) ** 2, axis=1))))
        return Pose(np.ravel(tvec), Rotation.from_rotvec(np.ravel(rvec)).as_quat()), view, error
