"""The stand-in as a command: its options and the serving loop (``skilldsl xarm-standin`` and
``python -m skilldsl.xarm.standin`` share them)."""

from __future__ import annotations

import time

EXIT_OK = 0


def add_arguments(parser) -> None:
    parser.add_argument("--address", default="127.0.0.1",
                        help="the loopback address to serve on (default 127.0.0.1; any of 127.0.0.0/8)")
    parser.add_argument("--arm", metavar="NAME|FILE", help="the arm's robot file (default xarm6)")
    parser.add_argument("--scene", metavar="SCENE", help="simulate the cell's arm under physics in this scene")
    parser.add_argument("--start-q", metavar="Q1,...,Q6", help="the joint angles the arm starts at [rad] "
                        "(default: the robot file's home)")
    parser.add_argument("--seconds", type=float, default=None, help="stop after this long (default: never)")


def serve(args) -> int:
    from skilldsl.errors import UserError
    from skilldsl.xarm.controller import KinematicArm, PyBulletArm, SimulatedController
    from skilldsl.xarm.standin import XArmStandIn

    start = None
    if args.start_q:
        try:
            start = [float(v) for v in args.start_q.split(",")]
        except ValueError:
            raise UserError(f"--start-q {args.start_q!r}: joint angles in radians, comma-separated") from None
    if args.scene:
        from skilldsl.scenes.load import load_scene
        from skilldsl.sim import PyBulletRobot

        robot = PyBulletRobot(load_scene(args.scene, "pybullet"), arm=args.arm)
        if start is not None:
            robot.servo(start)
            robot.advance(1.0)
        arm = PyBulletArm(robot)
    else:
        arm = KinematicArm(args.arm, start)
    try:
        standin = XArmStandIn(args.address, SimulatedController(arm)).start()
    except OSError as error:
        raise UserError(str(error)) from None
    print(f"xArm stand-in (a test double) on {args.address}: ports 502, 30001-30003; Ctrl-C stops it", flush=True)
    try:
        deadline = None if args.seconds is None else time.monotonic() + args.seconds
        while deadline is None or time.monotonic() < deadline:
            time.sleep(0.2)
    finally:
        standin.stop()
        arm.close()
    return EXIT_OK
