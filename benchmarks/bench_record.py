"""Cost of recording a run (``skilldsl run --record``): the same POUR_DRINK episode with and without it.

Runs tasks/pour_drink.task on the PyBullet cell (scenario 1, seed 0) alternately plain and recorded, and
prints the median wall time of each, their ratio, where the recording's time goes (overview frames rendered,
H.264 encoding, wrist images, state samples) and the size of the recording. The traces of the two runs are
compared: recording must not change the run.

    python benchmarks/bench_record.py [--repeat 3] [--fps 5]
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from _timing import Timers  # benchmarks/ is on sys.path when a script runs

import skilldsl
from skilldsl.replay import RunRecorder
from skilldsl.replay.overview import OverviewCamera
from skilldsl.replay.series import RobotSeries
from skilldsl.replay.video import Mp4Writer
from skilldsl.replay.wrist import WristImages
from skilldsl.sim import PyBulletRobot

TASK = Path(__file__).resolve().parents[1] / "tasks" / "pour_drink.task"


def episode(folder: Path, record: bool, fps: float) -> float:
    """Wall seconds of one run; writes ``folder/trace.jsonl`` (and the recording when ``record``)."""
    compiled = skilldsl.api.compile(skilldsl.load_task(TASK))
    started = time.perf_counter()
    with PyBulletRobot("scenario1", seed=0) as robot:
        if record:
            recorder = RunRecorder(folder, fps=fps)
            skilldsl.run_task(compiled, robot=robot, trace=recorder.trace_path, recorder=recorder.attach)
            recorder.close()
        else:
            folder.mkdir(parents=True, exist_ok=True)
            skilldsl.run_task(compiled, robot=robot, trace=folder / "trace.jsonl")
    return time.perf_counter() - started


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--fps", type=float, default=5.0)
    args = parser.parse_args()
    timers = Timers()
    timers.wrap(OverviewCamera, "render", "overview frames rendered")
    timers.wrap(Mp4Writer, "write", "H.264 encoding")
    timers.wrap(WristImages, "__call__", "wrist images (detection, drawing, JPEG)")
    timers.wrap(RobotSeries, "sample", "state samples")
    plain, recorded = [], []
    with tempfile.TemporaryDirectory() as tmp:
        episode(Path(tmp) / "warm-up", False, args.fps)  # trains or loads the skills' models once
        for round_ in range(args.repeat):
            plain.append(episode(Path(tmp) / f"plain{round_}", False, args.fps))
            recorded.append(episode(Path(tmp) / f"recorded{round_}", True, args.fps))
        same = all((Path(tmp) / f"plain{r}" / "trace.jsonl").read_text()
                   == (Path(tmp) / f"recorded{r}" / "trace.jsonl").read_text() for r in range(args.repeat))
        folder = Path(tmp) / "recorded0"
        size = sum(f.stat().st_size for f in folder.rglob("*") if f.is_file())
        video = (folder / "overview.mp4").stat().st_size
        page = skilldsl.replay.write_page(folder, Path(tmp) / "replay.html").stat().st_size
    print(f"POUR_DRINK, scenario 1, seed 0, {args.fps:g} fps, median of {args.repeat}")
    print(f"  plain run        {statistics.median(plain):7.2f} s wall")
    print(f"  recorded run     {statistics.median(recorded):7.2f} s wall")
    print(f"  ratio            {statistics.median(recorded) / statistics.median(plain):7.2f}")
    print(f"  traces identical {same}")
    for label, seconds in timers.seconds.items():
        print(f"  {label:<40} {seconds / args.repeat:6.2f} s per recorded run")
    print(f"  recording {size / 1e6:.2f} MB (video {video / 1e6:.2f} MB), replay page {page / 1e6:.2f} MB")


if __name__ == "__main__":
    main()
