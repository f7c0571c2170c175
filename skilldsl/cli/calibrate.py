"""``skilldsl calibrate camera|hand-eye``: a camera's intrinsics from board images; its mount on the TCP.

``calibrate camera IMAGES... --board charuco:7x5,0.04,0.03 -o camera.yaml`` finds the board in every image,
calibrates (OpenCV), prints the RMS reprojection error and warns when the views are too few or too alike.

``calibrate hand-eye --views views.yaml --camera camera.yaml --board ... -o my_xarm6.yaml`` solves for the
camera mount from images of a fixed board and the TCP pose of each, and writes a copy of the robot file
(``--arm``, default xarm6) with that mount. ``--sim`` collects the views itself in the simulated cell,
``--address IP`` with the xArm (its wrist camera: ``--camera-source``).
Exit code 0 when written (warnings included), 2 for invalid input or views too few to solve.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from skilldsl.errors import UserError

EXIT_OK = 0
EXAMPLES = """
skilldsl calibrate camera shots/*.png --board charuco:7x5,0.04,0.03 -o camera.yaml
skilldsl calibrate hand-eye --views shots/views.yaml --camera camera.yaml --board charuco:7x5,0.04,0.03 -o mine.yaml
skilldsl calibrate hand-eye --sim --board charuco:7x5,0.04,0.03 -o xarm6_sim.yaml --method park
"""


def register(subparsers) -> None:
    parser = subparsers.add_parser("calibrate", help="calibrate a camera and its mount on the arm",
                                   description="Camera and hand-eye calibration from ChArUco board images.")
    commands = parser.add_subparsers(dest="calibrate_command", metavar="COMMAND", required=True)
    board_help = ("the board: charuco:SQUARES_XxSQUARES_Y,SQUARE_M,MARKER_M[,DICTIONARY], sides as printed [m] "
                  "(dictionary default DICT_5X5_100)")

    camera = commands.add_parser("camera", help="intrinsics and distortion from board images",
                                 description="Intrinsics and lens distortion of a camera from images of a "
                                             "ChArUco board held at different places, distances and tilts.")
    camera.add_argument("images", nargs="+", metavar="IMAGE|FOLDER", help="board images (or folders of them)")
    camera.add_argument("--board", required=True, metavar="SPEC", help=board_help)
    camera.add_argument("-o", "--output", required=True, metavar="camera.yaml", help="the camera file to write")
    camera.add_argument("--name", default="", help="what the camera is (written into the file)")
    camera.add_argument("--k3", action="store_true",
                        help="estimate the third radial coefficient too (wide-angle lenses; needs many views)")
    camera.add_argument("--json", action="store_true", help="print the result as one JSON object")
    camera.set_defaults(handler=run_camera)

    hand_eye = commands.add_parser("hand-eye", help="the camera's mount on the TCP, into a robot file",
                                   description="The wrist camera's pose on the TCP from views of a fixed board, "
                                               "written into a copy of the robot file.")
    source = hand_eye.add_mutually_exclusive_group(required=True)
    source.add_argument("--views", metavar="views.yaml",
                        help="images of the board and the TCP pose of each (docs/real-cell.md)")
    source.add_argument("--sim", action="store_true",
                        help="collect the views in the simulated cell: a board on the table, the arm moving the "
                             "wrist camera around it")
    source.add_argument("--address", metavar="IP",
                        help="collect the views with the xArm at this address (its wrist camera: --camera and "
                             "--camera-source): the arm moves around the board it sees from where it stands")
    hand_eye.add_argument("--board", required=True, metavar="SPEC", help=board_help)
    hand_eye.add_argument("--camera", metavar="camera.yaml",
                          help="the camera file (required with --views; with --sim default: the simulated "
                               "camera's own intrinsics)")
    hand_eye.add_argument("--arm", metavar="NAME|FILE",
                          help="the robot file to copy (a shipped robot, default xarm6, or a file)")
    hand_eye.add_argument("--method", default="tsai", choices=("tsai", "park", "horaud", "andreff", "daniilidis"),
                          help="OpenCV's hand-eye method (default tsai)")
    hand_eye.add_argument("-o", "--output", required=True, metavar="robot.yaml",
                          help="the robot file to write (a new file: the input is never changed)")
    hand_eye.add_argument("--camera-source", metavar="SOURCE", help="--address: the wrist camera's device or URL")
    hand_eye.add_argument("--speed-scale", type=float, default=0.5, metavar="S",
                          help="--address: the arm's speed between views, as on run (default 0.5)")
    hand_eye.add_argument("--count", type=int, default=12, metavar="N",
                          help="--sim, --address: views to collect (default 12)")
    hand_eye.add_argument("--seed", type=int, default=0, help="--sim, --address: seed of the views (and the noise)")
    hand_eye.add_argument("--save-views", metavar="DIR",
                          help="--sim, --address: also write the views (images, views.yaml)")
    hand_eye.add_argument("--json", action="store_true", help="print the result as one JSON object")
    hand_eye.set_defaults(handler=run_hand_eye)


def image_files(items: list[str]) -> list[Path]:
    """The image files named, folders expanded (their images in name order)."""
    from skilldsl.cameras.sources import IMAGE_SUFFIXES

    files = []
    for item in items:
        path = Path(item)
        if path.is_dir():
            found = sorted(p for p in path.iterdir() if p.suffix.lower() in IMAGE_SUFFIXES and p.is_file())
            if not found:
                raise UserError("holds no images", item)
            files += found
        elif path.is_file():
            files.append(path)
        else:
            raise UserError("no such image or folder", item)
    return files


def run_camera(args) -> int:
    from skilldsl.calibration.intrinsics import calibrate_camera
    from skilldsl.cameras.board import BoardDetector, BoardSpec
    from skilldsl.cameras.model import write_camera
    from skilldsl.cameras.sources import read_rgb
    from skilldsl.files.outputs import check_output

    spec = BoardSpec.parse(args.board)
    files = image_files(args.images)
    check_output(args.output, files)
    detector = BoardDetector(spec)
    views, size, missed = [], None, []
    for path in files:
        rgb = read_rgb(path)
        shape = (rgb.shape[1], rgb.shape[0])
        if size is not None and shape != size:
            raise UserError(f"image is {shape[0]}x{shape[1]} px, the first was {size[0]}x{size[1]}: one camera, "
                            "one size", str(path))
        size = shape
        view = detector.detect(rgb)
        (views.append(view) if view is not None else missed.append(path.name))
    calibration = calibrate_camera(views, spec, size, fix_k3=not args.k3, name=args.name)
    warnings = ([f"the board was not found in {len(missed)} of {len(files)} images: {', '.join(missed[:5])}"
                 + (" ..." if len(missed) > 5 else "")] if missed else []) + calibration.warnings
    model = calibration.model
    write_camera(model, args.output, files)
    if args.json:
        print(json.dumps({"output": str(args.output), **model.to_data(), "warnings": warnings}, indent=1))
    else:
        print(f"camera {size[0]}x{size[1]} px from {len(views)} of {len(files)} images of {spec}:")
        print(f"  fx {model.fx:.2f}  fy {model.fy:.2f}  cx {model.cx:.2f}  cy {model.cy:.2f} px")
        print(f"  distortion {', '.join(f'{v:.5f}' for v in model.distortion)}")
        print(f"  reprojection error {calibration.rms_px:.3f} px RMS (worst view "
              f"{calibration.view_errors_px.max():.3f} px)")
        print(f"camera file: {args.output}")
    _print_warnings(warnings)
    return EXIT_OK


def run_hand_eye(args) -> int:
    from skilldsl.calibration.hand_eye import calibrate_hand_eye
    from skilldsl.calibration.robot_file import pose_data, write_robot_with_mount
    from skilldsl.cameras.board import BoardSpec
    from skilldsl.cameras.model import load_camera
    from skilldsl.files.outputs import check_output
    from skilldsl.sim.description import load_robot

    spec = BoardSpec.parse(args.board)
    description = load_robot(args.arm)
    camera = load_camera(args.camera) if args.camera else None
    inputs = [p for p in (args.camera, args.views) if p]
    check_output(args.output, [description.source or "", *inputs])
    if (args.views or args.address) and camera is None:
        raise UserError("--camera is needed: the board's pose in each image needs the camera's intrinsics")
    if args.views:
        tcp_poses, boards, warnings = _recorded_views(args.views, spec, camera)
    else:
        tcp_poses, boards, warnings = _collected_views(args, spec, description, camera)
    calibration = calibrate_hand_eye(tcp_poses, boards, args.method)
    warnings += calibration.warnings
    source = description.source or str(Path(__file__).parents[1] / "robots" / f"{description.name}.yaml")
    moved = calibration.mount.distance_to(description.camera_mount)
    note = f"{calibration.method}, {calibration.views} views, board spread {calibration.spread_m * 1000:.2f} mm"
    write_robot_with_mount(source, calibration.mount, args.output, camera, note, inputs)
    if args.json:
        print(json.dumps({"output": str(args.output), "mount": pose_data(calibration.mount),
                          "method": calibration.method, "views": calibration.views,
                          "spread_mm": round(calibration.spread_m * 1000, 3),
                          "spread_deg": round(calibration.spread_deg, 3),
                          "change_from_input_mm": round(moved[0] * 1000, 3),
                          "change_from_input_deg": round(moved[1], 3),
                          "warnings": warnings}, indent=1))
    else:
        mount = pose_data(calibration.mount)
        print(f"camera mount ({calibration.method}, {calibration.views} views): position "
              f"[{', '.join(f'{v * 1000:.2f}' for v in mount['position'])}] mm, rpy "
              f"[{', '.join(f'{v:.3f}' for v in mount['rpy_deg'])}] deg in the TCP frame")
        print(f"  the views agree within {calibration.spread_m * 1000:.2f} mm / {calibration.spread_deg:.2f} deg; "
              f"{moved[0] * 1000:.2f} mm / {moved[1]:.2f} deg from {description.name}'s mount")
        print(f"robot file: {args.output}")
    _print_warnings(warnings)
    return EXIT_OK


def _print_warnings(warnings: list[str]) -> None:
    for warning in warnings:
        print(f"warning: {warning}", file=sys.stderr)


def _recorded_views(path, spec, camera):
    from skilldsl.calibration.views_file import load_views
    from skilldsl.cameras.board import BoardDetector
    from skilldsl.cameras.sources import frame_of, read_rgb

    detector = BoardDetector(spec)
    tcp_poses, boards, missed = [], [], []
    for view in load_views(path):
        found = detector.pose(frame_of(read_rgb(view.image), camera, where=str(view.image)))
        if found is None:
            missed.append(view.image.name)
            continue
        tcp_poses.append(view.tcp)
        boards.append(found[0])
    warnings = [f"the board was not found in {len(missed)} images: {', '.join(missed[:5])}"] if missed else []
    return tcp_poses, boards, warnings


def _collected_views(args, spec, description, camera):
    """Views the simulated cell (``--sim``) or the xArm at ``--address`` collects, saved with ``--save-views``."""
    from skilldsl.calibration.views_file import save_views

    if args.save_views:
        save_folder = Path(args.save_views)
        if save_folder.exists() and (not save_folder.is_dir() or any(save_folder.iterdir())):
            raise UserError("exists and is not an empty folder; give a new one", args.save_views)
    skipped = []
    if args.sim:
        from skilldsl.calibration.simulated import collect_simulated_views

        views = collect_simulated_views(spec, description, args.count, args.seed, camera=camera, log=skipped.append)
    else:
        views = _views_on_the_arm(args, spec, description, skipped.append)
    if args.save_views:
        save_views(args.save_views, views, str(spec))
    return [v.tcp for v in views], [v.board_in_camera for v in views], skipped


def _views_on_the_arm(args, spec, description, log):
    from skilldsl.calibration.collect import collect_views
    from skilldsl.cameras.board import BoardDetector
    from skilldsl.xarm.connect import make_xarm

    if not args.camera_source:
        raise UserError("--address needs --camera-source: the wrist camera's device number or URL")
    if not 0 < args.speed_scale <= 1:
        raise UserError(f"--speed-scale {args.speed_scale:g}: must be in (0, 1]")
    robot = make_xarm(arm=description, address=args.address, camera=args.camera, camera_source=args.camera_source,
                      speed_scale=args.speed_scale)
    try:
        return collect_views(robot, robot.camera_frame, BoardDetector(spec), description.camera_mount, args.count,
                             args.seed, log)
    finally:
        robot.close()
