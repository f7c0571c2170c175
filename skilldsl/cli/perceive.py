"""``skilldsl perceive SOURCE --camera camera.yaml``: the ArUco tags a camera sees and their poses.

SOURCE is an OpenCV device number (``0``), a stream URL, a video file, a folder of images (a ``run --record``
folder: its wrist images), or ``sim[:SCENE]``, the simulated wrist camera at the home pose of a cell built
from SCENE. Each image's tags are printed (``--json``: one JSON document): poses in the camera frame
(OpenCV axes: x right, y down, z forward), or in the robot base frame for the simulated camera, whose pose is
known. A file source is read to its end (or ``--frames N``); a device or stream gives ``--frames`` images
(default 1). Exit code 0, 2 for invalid input.
"""

from __future__ import annotations

import json
import sys
from itertools import islice

from skilldsl.errors import UserError

EXIT_OK = 0
EXAMPLES = """
skilldsl perceive 0 --camera camera.yaml --markers 1,2,3       # the wrist camera, device 0
skilldsl perceive runs/pour/wrist --camera wrist_sim.yaml --json  # a recording's wrist images
skilldsl perceive sim:scenario1                               # the simulated wrist camera in scenario 1
"""


def register(subparsers) -> None:
    parser = subparsers.add_parser("perceive", help="print the tags a camera sees and their poses",
                                   description="Detect ArUco tags in a camera's images and print their poses.")
    parser.add_argument("source", metavar="SOURCE",
                        help="a device number, a stream URL, a video file, a folder of images (a recording), or "
                             "sim[:SCENE] for the simulated wrist camera")
    parser.add_argument("--camera", metavar="camera.yaml",
                        help="the camera file (intrinsics and distortion; required except for sim)")
    parser.add_argument("--markers", type=_ids, metavar="ID,ID,...", help="only these tag ids")
    parser.add_argument("--marker-size", type=float, default=None, metavar="M",
                        help="side of the tags' black square [m] (default 0.03, the cell's)")
    parser.add_argument("--dictionary", default=None, metavar="NAME", help="ArUco dictionary (default DICT_6X6_50)")
    parser.add_argument("--frames", type=int, default=None, metavar="N",
                        help="read at most N images (default: all of a file source, 1 of a device)")
    parser.add_argument("--arm", metavar="NAME|FILE", help="sim: the simulated arm (default xarm6)")
    parser.add_argument("--json", action="store_true", help="print one JSON document")
    parser.set_defaults(handler=run)


def _ids(text: str) -> set[int]:
    import argparse

    try:
        ids = {int(part) for part in text.split(",") if part.strip()}
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected tag ids such as 1,2,3, not {text!r}") from None
    if not ids or min(ids) < 0:
        raise argparse.ArgumentTypeError(f"expected tag ids such as 1,2,3, not {text!r}")
    return ids


def run(args) -> int:
    from skilldsl.perception.aruco import DEFAULT_DICTIONARY, DEFAULT_MARKER_SIZE_M, MarkerDetector

    if args.frames is not None and args.frames < 1:
        raise UserError("--frames must be at least 1")
    size = DEFAULT_MARKER_SIZE_M if args.marker_size is None else args.marker_size
    if not 0 < size < 10:
        raise UserError(f"--marker-size {size:g}: a tag's side in metres")
    try:
        detector = MarkerDetector(args.dictionary or DEFAULT_DICTIONARY, size)
    except ValueError as error:
        raise UserError(f"--dictionary: {error}") from None
    source, robot, in_base = _open(args)
    try:
        limit = args.frames if args.frames is not None else (1 if _is_live(source) else None)
        frames = [_frame_report(shot, detector, args.markers) for shot in islice(source, limit)]
    finally:
        source.close()
        if robot is not None:
            robot.close()
    if args.json:
        print(json.dumps({"source": args.source, "description": source.description,
                          "frame": "base" if in_base else "camera", "images": frames}, indent=1))
        return EXIT_OK
    print(f"{source.description}: {len(frames)} images, tag poses in the {'base' if in_base else 'camera'} frame "
          "(position [m], roll pitch yaw [deg])")
    for report in frames:
        tags = report["markers"]
        print(f"{report['label']}: {len(tags)} tags" + (":" if tags else ""))
        for tag in tags:
            print(f"  id {tag['id']:>3}  [{', '.join(f'{v:+.4f}' for v in tag['position'])}]  "
                  f"[{', '.join(f'{v:+7.2f}' for v in tag['rpy_deg'])}]  {tag['reprojection_error_px']:.2f} px")
    if not any(report["markers"] for report in frames):
        print("no tags found", file=sys.stderr)
    return EXIT_OK


def _open(args):
    """(source, robot to close or None, poses in the base frame?) for ``args.source``."""
    from skilldsl.cameras.model import load_camera
    from skilldsl.cameras.sources import RobotCamera, open_source

    camera = load_camera(args.camera) if args.camera else None
    if args.source == "sim" or args.source.startswith("sim:"):
        from skilldsl import api

        scene = args.source.partition(":")[2] or None
        robot = api.make_robot("pybullet", scene=scene, arm=args.arm)
        source = RobotCamera(robot)
        if camera is not None:
            raise UserError("--camera: the simulated camera has its own intrinsics (the robot file's); drop it")
        return source, robot, True
    if args.arm:
        raise UserError("--arm applies to the simulated camera (SOURCE sim[:SCENE]) only")
    if camera is None:
        raise UserError("--camera camera.yaml is needed: perception needs the camera's intrinsics "
                        "(`skilldsl calibrate camera` writes them)")
    return open_source(args.source, camera), None, False


def _is_live(source) -> bool:
    from skilldsl.cameras.sources import LiveCamera, RobotCamera

    return isinstance(source, (LiveCamera, RobotCamera))


def _frame_report(shot, detector, wanted: set[int] | None) -> dict:
    detections = [d for d in detector.detect(shot.frame) if wanted is None or d.marker_id in wanted]
    return {"label": shot.label, "time": round(float(shot.frame.time), 4),
            "markers": [_tag(d) for d in sorted(detections, key=lambda d: d.marker_id)]}


def _tag(detection) -> dict:
    import numpy as np

    pose = detection.pose_base
    return {"id": detection.marker_id, "position": [round(float(v), 5) for v in pose.position],
            "quaternion": [round(float(v), 6) for v in pose.quaternion],
            "rpy_deg": [round(float(v), 3) for v in pose.rotation.as_euler("xyz", degrees=True)],
            "reprojection_error_px": round(float(detection.reprojection_error_px), 4),
            "corners_px": np.round(detection.corners, 2).tolist()}
