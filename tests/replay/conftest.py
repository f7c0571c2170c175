"""Shared runs for the replay tests: a short task with blackboard writes, a timeout that halts a wait, a
gripper motion and a look, recorded once on the kinematic robot and once on the PyBullet cell."""

from pathlib import Path

import pytest

import skilldsl
from skilldsl.replay import RunRecorder
from skilldsl.robot.kinematic import KinematicRobot

TASK = """\
task replay_fixture
marker box = 2
tree {
    sequence memory "main" {
        set bb.phase = 1
        look(box)
        wait(0.6 s)
        fallback memory "try" {
            timeout(0.3 s) {
                wait(1 s)
            }
            set bb.phase = 2
        }
        gripper close
        wait(0.4 s)
        set bb.phase = 3
    }
}
"""
SCENE = {"markers": {2: {"position": [0.45, 0.10, 0.05], "rpy_deg": [0, 0, 0]}}}


@pytest.fixture(scope="session")
def fixture_task(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("replay_task") / "fixture.task"
    path.write_text(TASK)
    return path


def record(task: Path, robot, folder: Path, fps: float = 5.0):
    """Run ``task`` on ``robot`` recorded into ``folder``; returns the run's result."""
    recorder = RunRecorder(folder, fps=fps)
    try:
        return skilldsl.run_task(task, robot=robot, trace=recorder.trace_path, recorder=recorder.attach)
    finally:
        recorder.close()


@pytest.fixture(scope="session")
def kinematic_recording(fixture_task, tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("kinematic") / "rec"
    result = record(fixture_task, KinematicRobot(SCENE), folder)
    assert result.succeeded, result.reason
    return folder


@pytest.fixture(scope="session")
def pybullet_recording(fixture_task, tmp_path_factory) -> Path:
    from skilldsl.sim import PyBulletRobot

    folder = tmp_path_factory.mktemp("pybullet") / "rec"
    with PyBulletRobot("scenario1", seed=3) as robot:
        result = record(fixture_task, robot, folder, fps=5.0)
    assert result.succeeded, result.reason
    return folder
