"""``skilldsl demos import FORMAT SOURCE... --into SKILL`` and ``skilldsl demos export SKILL --to lerobot DIR``.

``import`` reads LeRobot datasets, robomimic HDF5 files or ROS 2 bags (:mod:`skilldsl.datasets`) through a
mapping given by ``--mapping FILE`` and the flags (each flag overrides the file), converts every episode first
and then writes them as ``SKILL/demos/<source>_<episode>.csv``: a mismatch is an error before anything is
written, and an existing file is never overwritten. ``export`` writes a skill's demonstrations (and ``run
--record`` recordings, with ``--recording``) as a LeRobot v3.0 dataset into a new or empty folder.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

from skilldsl.errors import UserError

EXIT_OK = 0
SKILL_YAML = """name: {name}
description: "imported from {source}"
encoder: gmr
"""
#: mapping settings and their flags
FLAGS = {"position": "--position", "orientation": "--orientation", "orientation_format": "--orientation-format",
         "gripper": "--gripper", "gripper_range": "--gripper-range", "units": "--units", "frame": "--frame",
         "time": "--time", "fps": "--fps", "pose_topic": "--pose-topic", "tf": "--tf"}


def register(commands) -> None:
    from skilldsl.datasets import FORMATS, ORIENTATION_FORMATS, UNITS

    bring = commands.add_parser("import", help="import demonstrations from LeRobot, robomimic or a ROS 2 bag",
                                description="Import the episodes of SOURCE (a LeRobot dataset folder, a robomimic "
                                            "HDF5 file, or ROS 2 bags, one demonstration each) into the skill "
                                            "folder SKILL as CSV demonstrations. Needs pip install "
                                            "'skilldsl[datasets]'.")
    bring.add_argument("format", choices=FORMATS, metavar="FORMAT", help=", ".join(FORMATS))
    bring.add_argument("sources", nargs="+", metavar="SOURCE", help="dataset folder, HDF5 file or bag")
    bring.add_argument("--into", required=True, metavar="SKILL", help="skill folder (created if missing)")
    bring.add_argument("--mapping", metavar="FILE", help="a mapping file (docs/datasets.md)")
    bring.add_argument("--position", metavar="FIELD", help="the TCP position field, e.g. observation.state[0:3]")
    bring.add_argument("--orientation", metavar="FIELD", help="the TCP orientation field")
    bring.add_argument("--orientation-format", choices=ORIENTATION_FORMATS, help="quaternion order or rotvec")
    bring.add_argument("--gripper", metavar="FIELD", help="the gripper field (one component)")
    bring.add_argument("--gripper-range", nargs=2, type=float, metavar=("CLOSED", "OPEN"),
                       help="the source's gripper values for closed and open")
    bring.add_argument("--units", choices=tuple(UNITS), help="units of the position (default m)")
    bring.add_argument("--frame", nargs=6, type=float, metavar=("X", "Y", "Z", "ROLL", "PITCH", "YAW"),
                       help="the source's frame in the robot base frame [m, deg]")
    bring.add_argument("--time", metavar="FIELD", help="a field with each sample's time [s]")
    bring.add_argument("--fps", type=float, metavar="HZ", help="samples per second where the source has no times")
    bring.add_argument("--pose-topic", metavar="TOPIC", help="ROS 2 bags: the TCP's PoseStamped topic")
    bring.add_argument("--tf", nargs=2, metavar=("PARENT", "TCP"), help="ROS 2 bags: the TCP as a /tf transform")
    bring.add_argument("--json", action="store_true", help="print one JSON list: path, episode, duration, samples")
    bring.set_defaults(handler=run_import)
    export = commands.add_parser("export", help="write a skill's demonstrations as a LeRobot dataset",
                                 description="Write the demonstrations of SKILL (and run recordings) as a LeRobot "
                                             "v3.0 dataset in a new or empty folder. Needs pip install "
                                             "'skilldsl[datasets]'.")
    export.add_argument("skill", metavar="SKILL", help="skill folder (or NAME for skills/NAME)")
    export.add_argument("--to", nargs=2, required=True, metavar=("FORMAT", "DIR"), help="lerobot DIR")
    export.add_argument("--recording", action="append", default=[], metavar="DIR",
                        help="also a `skilldsl run --record` recording (repeatable)")
    export.add_argument("--fps", type=int, default=50, help="frames per second of the dataset (default 50)")
    export.add_argument("--task", help="the task text of the skill's episodes (default: its description)")
    export.set_defaults(handler=run_export)


def run_import(args) -> int:
    from skilldsl.datasets import lerobot, robomimic, rosbag
    from skilldsl.datasets.mapping import load_mapping
    from skilldsl.demos import save_demo
    from skilldsl.demos.io import MIN_SAMPLES
    from skilldsl.files.limits import MAX_DEMO_SPAN, MIN_DEMO_SPAN

    flags = {key: (getattr(args, key), flag) for key, flag in FLAGS.items()}
    mapping = load_mapping(args.mapping, flags)
    readers = {"lerobot": lerobot.read_episodes, "robomimic": robomimic.read_episodes, "rosbag": rosbag.read_episodes}
    folder = Path(args.into)
    demos = folder / "demos"
    converted = []
    for source in args.sources:
        episodes, complete = readers[args.format](source, mapping)
        for episode in episodes:
            trajectory = complete.trajectory(episode)
            if len(trajectory) < MIN_SAMPLES or not MIN_DEMO_SPAN <= trajectory.duration <= MAX_DEMO_SPAN:
                raise UserError(f"episode {episode.name}: {len(trajectory)} samples over {trajectory.duration:g} s; a "
                                f"demonstration has at least {MIN_SAMPLES} samples over {MIN_DEMO_SPAN:g} to "
                                f"{MAX_DEMO_SPAN:g} s", episode.source)
            path = demos / f"{_safe(Path(source).stem)}_{_safe(episode.name)}.csv"
            if path.exists() or any(path == p for p, _, _ in converted):
                raise UserError("exists already: import into another skill, or remove it first", str(path))
            converted.append((path, episode.name, trajectory))
    if not converted:
        raise UserError("no episodes in the source", args.sources[0])
    demos.mkdir(parents=True, exist_ok=True)
    if not (folder / "skill.yaml").exists():
        (folder / "skill.yaml").write_text(SKILL_YAML.format(name=_safe(folder.resolve().name),
                                                              source=f"{args.format} {args.sources[0]}"))
    records = []
    for path, episode, trajectory in converted:
        save_demo(trajectory, path)
        records.append({"path": str(path), "episode": episode, "duration": trajectory.duration,
                        "samples": len(trajectory)})
        if not args.json:
            print(f"{path}: episode {episode}, {trajectory.duration:.2f} s, {len(trajectory)} samples")
    if args.json:
        print(json.dumps(records, indent=1))
    return EXIT_OK


def run_export(args) -> int:
    from skilldsl.cli.demos_check import demo_files, skill_folder
    from skilldsl.datasets.lerobot import write_dataset
    from skilldsl.demos import load_demo

    kind, out = args.to
    if kind != "lerobot":
        raise UserError(f"--to {kind}: the export format is lerobot")
    if not 1 <= args.fps <= 1000:
        raise UserError(f"--fps must be 1 to 1000, not {args.fps}")
    folder = skill_folder(args.skill)
    files, scale = demo_files(folder)
    task = args.task or _description(folder) or folder.resolve().name
    episodes = [(task, load_demo(path, scale)) for path in files]
    episodes += [_recording(path) for path in args.recording]
    out = Path(out)
    if out.exists() and (not out.is_dir() or any(out.iterdir())):
        raise UserError("the dataset folder must be new or empty (nothing is overwritten)", str(out))
    info = write_dataset(out, episodes, fps=args.fps)
    print(f"{out}: LeRobot {info['codebase_version']} dataset, {info['total_episodes']} episodes, "
          f"{info['total_frames']} frames at {info['fps']} fps")
    return EXIT_OK


def _description(folder: Path) -> str | None:
    from skilldsl.skills.settings import SKILL_FILE, SkillSettings

    if not (folder / SKILL_FILE).is_file():
        return None
    settings = SkillSettings.load(folder)
    return settings.description or settings.name


def _recording(folder: str):
    """(task text, trajectory) of a ``run --record`` recording's series."""
    import numpy as np

    from skilldsl.demos import Trajectory
    from skilldsl.replay.recording import Recording
    from skilldsl.replay.series import load_series
    from skilldsl.replay.trace import read_trace

    recording = Recording.load(folder)
    if recording.series is None:
        raise UserError("the recording has no series of the robot's state (series.json)", str(folder))
    series = load_series(recording.series)
    t = np.asarray(series["t"], dtype=float)
    keep = np.concatenate([[True], np.diff(t) > 0])        # a sample taken twice at one time is taken once
    columns = [np.asarray(series[k], dtype=float)[keep] for k in ("x", "y", "z", "qx", "qy", "qz", "qw", "gripper")]
    task = read_trace(recording.trace).start.get("task") or Path(folder).name
    return f"run of {task}", Trajectory(t[keep], np.column_stack(columns[:3]), np.column_stack(columns[3:7]),
                                        np.clip(columns[7], 0.0, 1.0))


def _safe(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", text).strip("_") or "episode"
