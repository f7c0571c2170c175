"""``skilldsl xarm-standin``: serve a simulated xArm controller on a local address (a test double).

The real SDK, and ``skilldsl run --robot xarm --address ADDRESS``, can then drive it: a kinematic xArm6
(joints follow the servo commands at up to 180 deg/s) or, with ``--scene``, the simulated cell's arm under
physics in that scene. Runs until Ctrl-C or SIGTERM. Port 502 needs root (or
``sysctl net.ipv4.ip_unprivileged_port_start=0``). Not a controller: see docs/real-cell.md.
"""

from __future__ import annotations

EXAMPLES = """
skilldsl xarm-standin --address 127.0.0.5          # then: skilldsl run TASK --robot xarm --address 127.0.0.5
skilldsl xarm-standin --address 127.0.0.6 --scene tasks/scenes/scenario1.yaml --start-q 0,-0.3,-1.7,0,2,-1.57
"""


def register(subparsers) -> None:
    from skilldsl.xarm.standin.command import add_arguments

    parser = subparsers.add_parser("xarm-standin", help="serve a simulated xArm controller (a test double)",
                                   description="A local stand-in of the xArm controller speaking the SDK's "
                                               "protocol, moving a simulated arm: for tests without the arm.")
    add_arguments(parser)
    parser.set_defaults(handler=run)


def run(args) -> int:
    from skilldsl.xarm.standin.command import serve

    return serve(args)
