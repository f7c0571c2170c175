"""``skilldsl run FILE``: compile a task and tick it against a robot, printing each skill's outcome.

Every task takes the same path (:mod:`skilldsl.launch`). Exit code 0 when the tree ends in SUCCESS (and, where
the scene has a scorer, the scorer agrees), 1 in FAILURE (or at the time limit), 2 for invalid input, 130
when interrupted by Ctrl-C and 143 by SIGTERM (the tree is halted first: running skills stop the robot, and
the trace ends with the halt and the summary). The trace path is checked before anything runs.
"""

from __future__ import annotations

import argparse
import json
import logging
import math
import sys
from typing import TYPE_CHECKING

from skilldsl.cli.console import paint_status
from skilldsl.errors import UserError
from skilldsl.files.outputs import check_output
from skilldsl.launch.robots import ROBOT_KINDS
from skilldsl.runtime.defaults import DEFAULT_MAX_TIME, DEFAULT_TICK_HZ, TICK_HZ_RANGE
from skilldsl.xarm import options as xarm_options

if TYPE_CHECKING:
    from skilldsl.runtime.result import NodeOutcome

EXIT_OK, EXIT_FAILED = 0, 1
log = logging.getLogger(__name__)
EXAMPLES = """
skilldsl run tasks/pour_drink.task                   # the simulated xArm6 cell, headless
skilldsl run tasks/pour_drink.task --robot kinematic --scene scene.yaml   # a dry run, marker poses from a file
skilldsl run tasks/pour_drink.task --param container=3 --seed 2 --trace run.jsonl
skilldsl run tasks/wipe_table.task --disturb at=6,duration=1.5,force=40
skilldsl run tasks/peg_ring.task --robot kinematic      # a dry run in the peg-in-ring scene's poses
skilldsl run tasks/pour_drink.task --disturb occlusion:at=0,duration=2
"""


def register(subparsers) -> None:
    parser = subparsers.add_parser("run", help="run a task on a robot",
                                   description="Compile a task file and tick it against a robot.")
    parser.add_argument("file", metavar="FILE", help="task file (.task or .yaml)")
    parser.add_argument("--robot", choices=list(ROBOT_KINDS), default="pybullet",
                        help="; ".join(f"{kind.name}: {kind.description}" for kind in ROBOT_KINDS.values())
                        + " (default pybullet)")
    parser.add_argument("--scene", metavar="SCENE.yaml",
                        help="scene file of the robot's world, for every robot (docs/scenes.md; default: "
                             "scenes/<task>.yaml or scenes/default.yaml beside the task, else the task's cell)")
    parser.add_argument("--arm", metavar="NAME|FILE",
                        help="the arm: a shipped robot (xarm6, the default) or a robot file (docs/robots.md; "
                             "for --robot xarm one with the calibrated camera mount)")
    parser.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                        help="override a task parameter (repeatable)")
    parser.add_argument("--seed", type=int, default=0, help="random seed of the simulation (default 0)")
    parser.add_argument("--trace", metavar="PATH", help="write a JSON-lines trace of the run here")
    parser.add_argument("--json", action="store_true", help="print the result as one JSON object")
    parser.add_argument("--max-time", type=_positive, default=DEFAULT_MAX_TIME, metavar="S",
                        help=f"halt the tree after S seconds of robot time (default {DEFAULT_MAX_TIME:g})")
    parser.add_argument("--tick-hz", type=_tick_hz, default=DEFAULT_TICK_HZ, metavar="HZ",
                        help=f"tick frequency in robot time (default {DEFAULT_TICK_HZ:g}, "
                             f"{TICK_HZ_RANGE[0]:g} to {TICK_HZ_RANGE[1]:g})")
    parser.add_argument("--disturb", action="append", default=[], metavar="[KIND:]key=value,...",
                        help="disturb the run (repeatable; docs/scenes.md#disturbances): push the end effector "
                             "(at=4,duration=1.5,force=30[,direction=DEG] or force=FX,FY,FZ [N]), "
                             "move:at=S,object=NAME,offset=DX,DY, occlusion:at=S,duration=S, slip:at=S,angle=DEG")
    parser.add_argument("--record", metavar="DIR",
                        help="record the run into DIR: the trace, time series of the TCP, gripper and wrench, and "
                             "on the simulated cell an MP4 of an overview camera and the wrist images with the "
                             "tags found (replay it with `skilldsl view DIR`)")
    parser.add_argument("--record-fps", type=_positive, default=5.0, metavar="FPS",
                        help="overview video frames per second of robot time (default 5)")
    xarm_options.add_arguments(parser)
    parser.set_defaults(handler=run)


def _positive(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, not {text!r}") from None
    if not 0 < value < math.inf:
        raise argparse.ArgumentTypeError(f"expected a positive finite number, not {text!r}")
    return value


def _tick_hz(text: str) -> float:
    value = _positive(text)
    low, high = TICK_HZ_RANGE
    if not low <= value <= high:
        raise argparse.ArgumentTypeError(f"expected {low:g} to {high:g} Hz, not {text!r}")
    return value


def _print_outcome(outcome: NodeOutcome) -> None:
    """One line per skill (and per failed or halted action) as it ends."""
    if outcome.kind != "skill" and outcome.status == "SUCCESS":
        return
    name = outcome.node.rsplit("/", 1)[-1]
    status = paint_status(outcome.status, sys.stdout, 8)
    print(f"  {name:<24} {status} {outcome.start:7.2f}-{outcome.end:.2f} s  {outcome.message}", flush=True)


def run(args) -> int:
    from skilldsl.launch.run import Episode, prepare

    if args.record and args.trace:
        raise UserError("--record writes the trace into DIR/trace.jsonl; drop --trace")
    prepared = prepare(Episode(args.file, scene=args.scene, robot=args.robot, arm=args.arm, params=args.param,
                               disturbances=args.disturb, seed=args.seed,
                               robot_options=xarm_options.robot_options(args)))
    task = prepared.task
    if args.trace:
        check_output(args.trace, _inputs(prepared, args), make_parents=True)
    _announce_training(prepared.compiled)
    if not args.json:
        print(f"task {task.name} on the {args.robot} robot in scene {prepared.scene.name}", flush=True)
    recorder = _recorder(args)
    trace = recorder.trace_path if recorder is not None else args.trace
    try:
        result = prepared.tick(trace=trace, tick_hz=args.tick_hz, max_time=args.max_time,
                               listener=None if args.json else _print_outcome,
                               recorder=None if recorder is None else recorder.attach)
    except KeyboardInterrupt as interruption:
        _report_halt(task, trace, interruption)
        raise
    except (OSError, ValueError) as error:  # e.g. an unwritable trace path
        raise UserError(str(error)) from None
    finally:
        if recorder is not None:
            recorder.close()
        prepared.close()
    if args.json:
        print(json.dumps(result.to_dict(), indent=1, default=str))
    else:
        _print_result(task, result, args.trace, recorder)
    return EXIT_OK if result.passed else EXIT_FAILED


def _inputs(prepared, args) -> list:
    """What the trace must not overwrite: the task's files, the scene and robot files, the skills' files."""
    from skilldsl.lang.loader import source_files

    skills = [file for binding in prepared.compiled.skills.values() for file in binding.skill.input_files()]
    return [*source_files(prepared.task), args.scene, args.arm, *skills]


def _announce_training(compiled) -> None:
    announced = set()
    for name, binding in compiled.skills.items():
        model = (binding.folder.resolve(), binding.encoder_name)
        if model not in announced and binding.needs_training():
            announced.add(model)
            log.info(f"skill {name}: training {binding.encoder_name} on first use (cached in {binding.folder})")


def _print_result(task, result, trace, recorder) -> None:
    """The run's last lines: the tree's status, the scorer's verdict where the scene has one, the files."""
    reason = f" ({result.reason})" if result.reason else ""
    status = paint_status(result.status, sys.stdout)
    line = (f"task {task.name}: {status}{reason} after {result.duration:.2f} s of robot time, "
            f"{result.ticks} ticks, {result.wall_time:.2f} s wall time")
    if result.score is not None:
        verdict = paint_status("SUCCESS" if result.score.success else "FAILURE", sys.stdout)
        line += f"; scored by {result.score.scorer}: {verdict} ({result.score.summary})"
    print(line)
    if trace:
        print(f"trace: {trace}")
    if recorder is not None:
        print(f"recording: {recorder.folder} (replay it with `skilldsl view {recorder.folder}`)")


def _recorder(args):
    """The recorder of ``--record DIR``, or None."""
    if not args.record:
        return None
    from skilldsl.replay import RunRecorder

    return RunRecorder(args.record, fps=args.record_fps)


def _report_halt(task, trace, interruption: KeyboardInterrupt) -> None:
    """Say that an interrupted run halted its tree (stopping the robot), when it had started."""
    halted = getattr(interruption, "run_result", None)
    if halted is not None:
        print(f"task {task.name}: halted after {halted.duration:.2f} s of robot time, robot stopped"
              + (f"; trace: {trace}" if trace else ""), file=sys.stderr)
