"""The command-line options of the ``xarm`` robot kind (argparse only: ``run --help`` imports this)."""

from __future__ import annotations

import argparse


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """``--address``, ``--dry-run``, the wrist camera, ``--speed-scale`` and ``--ft-sensor`` of ``--robot xarm``."""
    group = parser.add_argument_group("the xArm (--robot xarm; docs/real-cell.md)")
    group.add_argument("--address", metavar="IP", help="the xArm controller's address")
    group.add_argument("--dry-run", action="store_true",
                       help="run the xArm driver against a simulated controller and the simulated cell's arm, "
                            "camera and scene: every check and command of the run, nothing sent")
    group.add_argument("--camera", metavar="camera.yaml", help="the wrist camera's file (skilldsl calibrate camera)")
    group.add_argument("--camera-source", metavar="SOURCE",
                       help="where its images come from: a device number or a stream URL")
    group.add_argument("--speed-scale", type=_scale, default=1.0, metavar="S",
                       help="slow every motion down to S times its speed, same path (0 < S <= 1; first runs: 0.25)")
    group.add_argument("--ft-sensor", action="store_true", help="the arm has the xArm F/T sensor: read it")


def _scale(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number in (0, 1], not {text!r}") from None
    if not 0 < value <= 1:
        raise argparse.ArgumentTypeError(f"expected a number in (0, 1], not {text!r}")
    return value


def robot_options(args) -> dict:
    """The options of ``make_xarm`` from parsed arguments; a :class:`UserError` for xArm options given to
    another robot."""
    from skilldsl.errors import UserError

    given = {"address": args.address, "dry_run": args.dry_run, "camera": args.camera,
             "camera_source": args.camera_source, "speed_scale": args.speed_scale, "ft_sensor": args.ft_sensor}
    if args.robot != "xarm":
        used = [f"--{k.replace('_', '-')}" for k, v in given.items() if v and not (k == "speed_scale" and v == 1.0)]
        if used:
            raise UserError(f"{', '.join(used)}: options of --robot xarm")
        return {}
    return given
