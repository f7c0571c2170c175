"""Recording the experiments' tasks (table wiping, peg-in-ring) in their scenes: the overview films a second
cell built from the scene (the tool, the parts, the ring), and recording does not change the run. A wiping run
is a long contact run (the pad pressed on the table, pushing parts), where anything done to the recorded
PyBullet client shows: the control test below does what a careless recorder would (reset a part to its own
pose each tick) and the comparison catches it."""

from __future__ import annotations

import json
import re
from pathlib import Path

import cv2
import numpy as np
import pybullet as p
import pytest

from skilldsl.cli import main
from skilldsl.replay import Recording, RunRecorder, read_trace
from skilldsl.replay.series import load_series
from skilldsl.sim.description import load_robot
from skilldsl.wiping.episode import TASK

#: robot time [s]: the reach (about 3 s), then 5 s of wiping in contact
WIPE_TIME = 8.0


class PerturbingRecorder:
    """A recorder that touches the recorded client: each tick it resets the last part to its own pose (what
    syncing tags into the recorded client, not a mirror, does). Recording must never do this."""

    def __init__(self, folder: Path) -> None:
        folder.mkdir()
        self.trace_path = folder / "trace.jsonl"

    def attach(self, robot, mirror=None):
        self.client, self.body = robot.world.client, p.getNumBodies(physicsClientId=robot.world.client) - 1
        return self.monitor

    def monitor(self, t: float) -> None:
        position, orientation = p.getBasePositionAndOrientation(self.body, physicsClientId=self.client)
        p.resetBasePositionAndOrientation(self.body, position, orientation, physicsClientId=self.client)


def _wipe(trace=None, recorder=None):
    """A short wiping run in the task's scene, as ``skilldsl run`` does it; (result, the pad's path)."""
    from skilldsl.launch.run import Episode, prepare

    with prepare(Episode(TASK, seed=0)) as run:
        result = run.tick(trace=recorder.trace_path if recorder is not None else trace, max_time=WIPE_TIME,
                          recorder=None if recorder is None else recorder.attach)
        return result, run.scoring.path.array()


@pytest.fixture(scope="module")
def plain_wipe(tmp_path_factory):
    trace = tmp_path_factory.mktemp("plain") / "trace.jsonl"
    return _wipe(trace=trace), trace


def test_recording_a_wiping_run_does_not_change_it(plain_wipe, tmp_path):
    (plain, plain_path), plain_trace = plain_wipe
    recorder = RunRecorder(tmp_path / "rec")
    try:
        recorded, recorded_path = _wipe(recorder=recorder)
    finally:
        recorder.close()
    assert plain.score.details["force_samples"] > 100        # the pad was in contact for most of the run
    # the pad's position at every control step, the contact forces, the trace: all the same
    assert np.array_equal(recorded_path, plain_path)
    assert recorded.score == plain.score
    assert (tmp_path / "rec" / "trace.jsonl").read_bytes() == plain_trace.read_bytes()
    # and the comparison would catch a recorder that touches the recorded client
    _, perturbed_path = _wipe(recorder=PerturbingRecorder(tmp_path / "p"))
    assert not np.array_equal(perturbed_path, plain_path)


def test_run_record_films_the_wiping_cell(plain_wipe, tmp_path, capsys):
    _, plain_trace = plain_wipe
    folder = tmp_path / "rec"
    code = main(["run", str(TASK), "--max-time", f"{WIPE_TIME:g}", "--record", str(folder)])
    assert code == 1, capsys.readouterr().err       # the time limit ends it before the table is clear
    assert f"recording: {folder}" in capsys.readouterr().out
    recording = Recording.load(folder)
    assert recording.trace.read_bytes() == plain_trace.read_bytes()
    frames = _frames(recording.video)
    assert len(frames) == recording.manifest["video"]["frames"] == int(WIPE_TIME * 5) + 1
    # the mirror has the wiper, the parts and the zone: the last frame differs from the first where the arm
    # moved, and shows the red parts and the green zone
    last = frames[-1]
    assert np.count_nonzero((last[..., 2] > 150) & (last[..., 1] < 60) & (last[..., 0] < 60)) > 20   # red (BGR)
    assert np.count_nonzero((last[..., 1] > 150) & (last[..., 2] < 120) & (last[..., 0] < 120)) > 200  # green
    assert np.abs(frames[-1].astype(int) - frames[0].astype(int)).max() > 100
    # the wrist camera's image at the start of the pass, and the series up to the time limit
    assert recording.wrist and recording.wrist[0]["t"] == 0.0
    xarm = load_robot("xarm6")
    assert cv2.imread(str(folder / recording.wrist[0]["file"])).shape == (xarm.camera_height, xarm.camera_width, 3)
    series = load_series(recording.series)
    assert series["t"][-1] == pytest.approx(WIPE_TIME, abs=0.05)
    assert max(abs(f) for f in series["fz"]) > 5            # the contact force of the wiping
    assert main(["view", str(folder)]) == 0
    assert "<video" in (folder / "replay.html").read_text()


def test_run_record_and_trace_together_is_invalid_input(tmp_path, capsys):
    code = main(["run", str(TASK), "--record", str(tmp_path / "r"), "--trace", str(tmp_path / "t.jsonl")])
    assert code == 2 and "drop --trace" in capsys.readouterr().err


def test_eval_record_failures_links_each_wiping_failure(tmp_path, capsys):
    out = tmp_path / "out"
    # experiments 1-3 only, each cut short by a 1 s limit: three failures
    code = main(["eval", str(TASK), "--campaign", "wiping", "--scenes", "0", "--max-time", "1", "--out", str(out),
                 "--no-progress", "--record-failures"])
    assert code == 0, capsys.readouterr().err
    report = (out / "wiping.md").read_text()
    for index in range(3):
        [link] = _linked(report, index)
        page = out / link
        trace = read_trace(page.parent / "trace.jsonl")
        assert trace.summary["reason"] == "time limit of 1 s reached"
        assert json.loads((page.parent / "recording.json").read_text())["video"]["frames"] == 6
    outcomes = json.loads((out / "wiping.outcomes.json").read_text())["outcomes"]
    assert [Path(o["replay"]).parent.name for o in outcomes] == ["0000", "0001", "0002"]


def _linked(report: str, index: int) -> list[str]:
    return re.findall(rf"\| {index}(?: \([^)]*\))? \| failure \| [^|]* \| \[replay.html\]\(([^)]+)\) \|", report)


def _frames(video: Path) -> list[np.ndarray]:
    capture = cv2.VideoCapture(str(video))
    frames = []
    while True:
        ok, frame = capture.read()
        if not ok:
            break
        frames.append(frame)
    capture.release()
    return frames


PEG_RING = Path(__file__).resolve().parents[2] / "tasks" / "peg_ring.task"
#: the peg starts above an estimate 3.2 mm off the ring centre: it lands on the chamfer, the BLS predicts, it goes in
ESTIMATE = (0.403, 0.001)


def test_recording_a_peg_ring_trial_does_not_change_it(tmp_path, capsys):
    from skilldsl.assembly.scene import peg_ring_scene
    from skilldsl.scenes.file import scene_yaml

    scene = tmp_path / "scene.yaml"
    scene.write_text(scene_yaml(peg_ring_scene(ESTIMATE)))
    start = ("--scene", str(scene), "--param", f"estimate=({ESTIMATE[0]}, {ESTIMATE[1]}, 0)")

    def run(*output):
        code = main(["run", str(PEG_RING), *start, "--seed", "2", "--json", *map(str, output)])
        assert code == 0, capsys.readouterr().err
        return json.loads(capsys.readouterr().out)

    plain = run("--trace", tmp_path / "plain.jsonl")
    recorded = run("--record", tmp_path / "rec")
    score = plain["score"]
    assert score["success"] and score["details"]["attempts"] >= 1   # the peg went in after a prediction
    for result in (plain, recorded):
        del result["wall_time"], result["trace_path"]
    assert recorded == plain                                 # the same insertion points, to the last bit
    assert (tmp_path / "rec" / "trace.jsonl").read_bytes() == (tmp_path / "plain.jsonl").read_bytes()
    recording = Recording.load(tmp_path / "rec")
    assert recording.manifest["video"]["frames"] == int(plain["duration"] * 5 + 1e-9) + 1
    series = load_series(recording.series)
    # tared as the tree sees it: no force in free air at the start, then contacts above its 1 N threshold
    force = np.linalg.norm([series["fx"], series["fy"], series["fz"]], axis=0)
    assert force[0] < 0.2 and force.max() > 1.0


def test_eval_record_failures_links_each_failed_peg_ring_trial(tmp_path, capsys):
    out = tmp_path / "out"
    # one trial per learning run, the tree's cut short by a 2 s limit: recorded failures; the blind spiral is
    # scripted (no tree to replay): listed without a link if it fails
    code = main(["eval", str(PEG_RING), "--trials", "1", "--max-time", "2", "--out", str(out), "--no-progress",
                 "--record-failures"])
    assert code == 0, capsys.readouterr().err
    report = (out / "peg_ring.md").read_text()
    for variant in ("bls", "bls_frozen"):
        [row] = [line for line in report.splitlines() if f"({variant} trial 0)" in line]
        assert re.search(r"\| failure \| not inserted after \d+ attempts \(FAILURE\) \|", row)
        [link] = re.findall(r"\[replay.html\]\(([^)]+)\)", row)
        trace = read_trace((out / link).parent / "trace.jsonl")
        assert trace.summary["reason"] == "time limit of 2 s reached"
    spiral = [line for line in report.splitlines() if "(spiral trial 0)" in line]
    assert all(line.endswith("| not recorded |") for line in spiral)
