"""Writing a calibrated camera into a robot file: a copy of the arm's file with the new ``camera`` block.

The input robot file is never changed. The copy keeps every other key; a URDF beside the input is named by
its absolute path so that the copy loads from wherever it is written. Given the camera file too, the copy's
simulated wrist camera takes the real camera's image size and vertical field of view, so that a dry run
(``--dry-run``) sees what the real camera would.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import yaml

from skilldsl.cameras.model import CameraModel
from skilldsl.geometry import Pose


def pose_data(pose: Pose) -> dict:
    """A pose as robot and scene files write it: position [m] and rpy_deg about the fixed x, y, z axes."""
    return {"position": [round(float(v), 6) for v in pose.position],
            "rpy_deg": [round(float(v), 4) for v in pose.rotation.as_euler("xyz", degrees=True)]}


def write_robot_with_mount(source: str | Path, mount: Pose, output: str | Path, camera: CameraModel | None = None,
                           note: str = "", inputs=()) -> Path:
    """Write ``output``: the robot file ``source`` with ``camera.mount`` = ``mount`` (and ``camera``'s size and
    field of view); ``output`` is checked first and may not be ``source`` or one of ``inputs``."""
    from skilldsl.files.inputs import load_yaml_file
    from skilldsl.files.outputs import check_output, write_atomic

    source = Path(source)
    target = check_output(output, [source, *inputs])
    data = load_yaml_file(source)
    urdf = source.parent / str(data["urdf"])
    if urdf.is_file():
        data["urdf"] = str(urdf.resolve())
    block = dict(data.get("camera") or {})
    block["mount"] = pose_data(mount)
    if camera is not None:
        block["width"], block["height"] = camera.width, camera.height
        block["fov_deg"] = round(float(np.degrees(2 * np.arctan2(camera.height / 2, camera.fy))), 4)
    data["camera"] = block
    header = (f"# {source.name} with the camera of `skilldsl calibrate hand-eye`" + (f" ({note})" if note else "")
              + "\n")
    write_atomic(target, header + yaml.safe_dump(data, sort_keys=False, default_flow_style=None))
    return target
