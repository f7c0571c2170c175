"""Cost of recording a run (``skilldsl run --record``): the same POUR_DRINK episode with and without it.

Runs tasks/pour_drink.task on the PyBullet cell (scenario 1, seed 0) alternately plain and recorded (or with
``--task wipe_table`` the wiping task in its own cell, whose overview films a second wiping cell), and
prints the median wall time of each, their ratio, where the recording's time goes (overview frames rendered,
H.264 encoding, wrist images, state samples) and the size of the recording. The traces of the two runs are
compared: recording must not change the run.

    python benchmarks/bench_record.py [--repeat 3] [--fps 5] [--task pour_drink|wipe_table] [--max-time S]

``--max-time`` cuts every run at S seconds of robot time, for a quick check (the default runs to the end).
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from _timing import Timers  # benchmarks/ is on sys.path when a script runs

import skilldsl
from skilldsl import api
from skilldsl.replay import RunRecorder
from skilldsl.replay.overview import OverviewCamera
from skilldsl.replay.series import RobotSeries
from skilldsl.replay.video import Mp4Writer
from skilldsl.replay.wrist import WristImages
from skilldsl.sim import PyBulletRobot

TASKS = Path(__file__).resolve().parents[1] / "tasks"


def episode(folder: Path, record: bool, fps: float, task: str = "pour_drink", max_time: float = 600.0) -> float:
    """Wall seconds of one run; writes ``folder/trace.jsonl`` (and the recording when ``record``)."""
    recorder = RunRecorder(folder, fps=fps) if record else None
    folder.mkdir(parents=True, exist_ok=True)
    trace = recorder.trace_path if recorder else folder / "trace.jsonl"
    started = time.perf_counter()
    if task == "wipe_table":
        from skilldsl.wiping.episode import EpisodeSpec, run_episode

        run_episode(EpisodeSpec("bench", seed=0, max_time=max_time), TASKS / "wipe_table.task", trace=trace,
                    recorder=recorder)
    else:
        compiled = api.compile(api.load_task(TASKS / f"{task}.task"))
        started = time.perf_counter()
        with PyBulletRobot("scenario1", seed=0) as robot:
            skilldsl.run_task(compiled, robot=robot, trace=trace, max_time=max_time,
                              recorder=recorder.attach if recorder else None)
    if recorder:
        recorder.close()
    return time.perf_counter() - started


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--fps", type=float, default=5.0)
    parser.add_argument("--task", choices=("pour_drink", "wipe_table"), default="pour_drink")
    parser.add_argument("--max-time", type=float, default=600.0, help="robot-time limit of each run [s]")
    args = parser.parse_args()
    run = {"fps": args.fps, "task": args.task, "max_time": args.max_time}
    timers = Timers()
    timers.wrap(OverviewCamera, "render", "overview frames rendered")
    timers.wrap(Mp4Writer, "write", "H.264 encoding")
    timers.wrap(WristImages, "__call__", "wrist images (detection, drawing, JPEG)")
    timers.wrap(RobotSeries, "sample", "state samples")
    plain, recorded = [], []
    with tempfile.TemporaryDirectory() as tmp:
        episode(Path(tmp) / "warm-up", False, **run)  # trains or loads the skills' models once
        for round_ in range(args.repeat):
            plain.append(episode(Path(tmp) / f"plain{round_}", False, **run))
            recorded.append(episode(Path(tmp) / f"recorded{round_}", True, **run))
        same = all((Path(tmp) / f"plain{r}" / "trace.jsonl").read_text()
                   == (Path(tmp) / f"recorded{r}" / "trace.jsonl").read_text() for r in range(args.repeat))
        folder = Path(tmp) / "recorded0"
        size = sum(f.stat().st_size for f in folder.rglob("*") if f.is_file())
        video = (folder / "overview.mp4").stat().st_size
        page = skilldsl.replay.write_page(folder, Path(tmp) / "replay.html").stat().st_size
    cell = "its own cell" if args.task == "wipe_table" else "scenario 1"
    print(f"{args.task}, {cell}, seed 0, {args.fps:g} fps, max time {args.max_time:g} s, median of {args.repeat}")
    print(f"  plain run        {statistics.median(plain):7.2f} s wall")
    print(f"  recorded run     {statistics.median(recorded):7.2f} s wall")
    print(f"  ratio            {statistics.median(recorded) / statistics.median(plain):7.2f}")
    print(f"  traces identical {same}")
    for label, seconds in timers.seconds.items():
        print(f"  {label:<40} {seconds / args.repeat:6.2f} s per recorded run")
    print(f"  recording {size / 1e6:.2f} MB (video {video / 1e6:.2f} MB), replay page {page / 1e6:.2f} MB")


if __name__ == "__main__":
    main()
