"""The hand-eye views file: images of a fixed board, each with the TCP pose when it was taken.

::

    board: charuco:7x5,0.04,0.03
    views:
      - image: 0000.png                       # relative to this file's folder
        tcp: {position: [0.37, 0.0, 0.53], quaternion: [0.7071, 0.7071, 0, 0]}   # base frame [m]
      - image: 0001.png
        tcp: {position: [0.41, 0.05, 0.47], rpy_deg: [175, 12, 80]}

``skilldsl calibrate hand-eye --views FILE`` reads it (a real arm: note the TCP pose the controller reports
for each shot); ``--save-views DIR`` writes one from the views it collected (``DIR/views.yaml`` and the images).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import cv2
import yaml

from skilldsl.geometry import Pose

VIEWS_FILE = "views.yaml"


@dataclass(frozen=True)
class RecordedView:
    """An image file and the TCP pose (base frame) it was taken from."""

    image: Path
    tcp: Pose


def load_views(path: str | Path) -> list[RecordedView]:
    """The views of a hand-eye views file (checked against its schema; errors located)."""
    from skilldsl.files.datafile import load_checked, pose_from_data

    data, _ = load_checked(path, "hand_eye_views", "hand-eye views")
    folder = Path(path).parent
    return [RecordedView(folder / view["image"], pose_from_data(view["tcp"])) for view in data["views"]]


def save_views(folder: str | Path, views, board: str) -> Path:
    """Write ``views`` (:class:`skilldsl.calibration.collect.HandEyeView`) into ``folder``: a PNG per view
    and ``views.yaml``; a folder that holds anything else is refused (nothing of the user's is overwritten)."""
    from skilldsl.errors import UserError
    from skilldsl.files.outputs import write_atomic

    folder = Path(folder)
    if folder.exists() and (not folder.is_dir() or any(folder.iterdir())):
        raise UserError("exists and is not an empty folder; give a new one", str(folder))
    folder.mkdir(parents=True, exist_ok=True)
    entries = []
    for k, view in enumerate(views):
        name = f"{k:04d}.png"
        cv2.imwrite(str(folder / name), cv2.cvtColor(view.frame.rgb, cv2.COLOR_RGB2BGR))
        tcp = view.tcp
        entries.append({"image": name, "tcp": {"position": [round(float(v), 6) for v in tcp.position],
                                               "quaternion": [round(float(v), 8) for v in tcp.quaternion]}})
    path = folder / VIEWS_FILE
    write_atomic(path, yaml.safe_dump({"board": board, "views": entries}, sort_keys=False,
                                      default_flow_style=None))
    return path
