"""``skilldsl xarm-standin``: serve a simulated xArm controller on a local address (a test double).

The real SDK, and ``skilldsl run --robot xarm --address ADDRESS``, can then drive it: a kinematic xArm6
(joints follow the servo commands at up to 180 deg/s) or, with ``--scene``, the simulated cell's arm under
physics in that scene. Runs until Ctrl-C or SIGTERM. Port 502 needs root (or
``sysctl net.ipv4.ip_unprivileged_port_start=0``). Not a controller: see docs/real-cell.md.
"""

from __future__ import annotations

import time

EXIT_OK = 0
EXAMPLES = """
skilldsl xarm-standin --address 127.0.0.5 &        # then: skilldsl run TASK --robot xarm --address 127.0.0.5
skilldsl xarm-standin --address 127.0.0.6 --scene tasks/scenes/scenario1.yaml --start-q 0,-0.3,-1.7,0,2,-1.57
"""


def register(subparsers) -> None:
    parser = subparsers.add_parser("xarm-standin", help="serve a simulated xArm controller (a test double)",
                                   description="A local stand-in of the xArm controller speaking the SDK's "
                                               "protocol, moving a simulated arm: for tests without the arm.")
    parser.add_argument("--address", default="127.0.0.1",
                        help="the loopback address to serve on (default 127.0.0.1; any of 127.0.0.0/8)")
    parser.add_argument("--arm", metavar="NAME|FILE", help="the arm's robot file (default xarm6)")
    parser.add_argument("--scene", metavar="SCENE", help="simulate the cell's arm under physics in this scene")
    parser.add_argument("--start-q", metavar="Q1,...,Q6", help="the joint angles the arm starts at [rad] "
                        "(default: the robot file's home)")
    parser.add_argument("--seconds", type=float, default=None, help="stop after this long (default: never)")
    parser.set_defaults(handler=run)


def run(args) -> int:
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
        from skilldsl import api

        robot = api.make_robot("pybullet", scene=args.scene, arm=args.arm)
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
