"""``skilldsl demos record SKILL --scene S [--arm A] [--script FILE]``: teach a skill by hand in the cell.

Opens the PyBullet window on the scene and records what a person does with the keyboard (and a SpaceMouse, when
``pyspacemouse`` finds one): :mod:`skilldsl.teaching.recorder` lists the keys. Each demonstration is saved as
the next ``SKILL/demos/recorded_NN.csv``. With ``--script`` the recorder runs without a window, driven by an
input script of timed key and axis events (:mod:`skilldsl.teaching.inputs`, docs/teaching.md).
"""

from __future__ import annotations

import os
from pathlib import Path

from skilldsl.errors import UserError

EXIT_OK = 0


def register(commands) -> None:
    record = commands.add_parser("record", help="teach a skill by hand in the PyBullet window",
                                 description="Drive the TCP and the gripper of the simulated arm with the keyboard "
                                             "(or a SpaceMouse); space starts and stops a demonstration, x throws "
                                             "it away, q quits. Each one is saved as SKILL/demos/recorded_NN.csv.")
    record.add_argument("skill", metavar="SKILL", help="skill folder (created if missing; or NAME for skills/NAME)")
    record.add_argument("--scene", required=True, metavar="SCENE",
                        help="the cell: a scene file, scenario1..4, random<seed> or empty")
    record.add_argument("--arm", metavar="NAME|FILE", help="the simulated arm (default xarm6; docs/robots.md)")
    record.add_argument("--script", metavar="FILE",
                        help="drive the recorder with an input script instead of the window (docs/teaching.md)")
    record.add_argument("--seed", type=int, default=0, help="seed of the cell (sensor noise; default 0)")
    record.add_argument("--speed", type=float, default=None, metavar="M_S",
                        help="TCP speed at full key or axis deflection [m/s] (default 0.1)")
    record.set_defaults(handler=run)


def _folder(text: str) -> Path:
    given = Path(text)
    if given.is_dir() or os.sep in text or text.startswith("."):
        return given
    return Path("skills") / text


def run(args) -> int:
    from skilldsl.sim import PyBulletRobot
    from skilldsl.sim.gui import Drawing
    from skilldsl.teaching.inputs import Inputs, KeyboardInput, SpaceMouseInput, load_script
    from skilldsl.teaching.recorder import Recorder, RecorderSettings

    script = load_script(args.script) if args.script else None
    if script is None and not os.environ.get("DISPLAY"):
        raise UserError("no display for the PyBullet window: run at a desktop (or under xvfb-run), or give "
                        "--script FILE to record without a window")
    folder = _folder(args.skill) / "demos"
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise UserError(f"cannot create the demonstration folder: {error.strerror or error}", str(folder)) from None
    settings = RecorderSettings(realtime=script is None)
    if args.speed is not None:
        if not 0 < args.speed <= 1.0:
            raise UserError(f"--speed must be in (0, 1] m/s, not {args.speed:g}")
        settings = RecorderSettings(speed_m_s=args.speed, realtime=script is None)
    with PyBulletRobot(args.scene, seed=args.seed, arm=args.arm, gui=script is None) as robot:
        if script is not None:
            source = script
        else:
            sources = [KeyboardInput(robot)]
            mouse = SpaceMouseInput.find()
            if mouse is not None:
                sources.append(mouse)
            source = Inputs(sources)
        drawing = Drawing(robot)
        drawing.look_at(robot.tcp_pose().position * [1.0, 1.0, 0.0])
        try:
            saved = Recorder(robot, source, folder, drawing, settings).run()
        finally:
            source.close()
    print(f"{len(saved)} demonstration{'s' * (len(saved) != 1)} saved in {folder}")
    return EXIT_OK
