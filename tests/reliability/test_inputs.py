"""Demonstrations, skill.yaml, task and scene files that are degenerate, unbounded or not regular files:
refused with ``path: error: ...`` before anything large is allocated, never blocking, never a traceback."""

from __future__ import annotations

import os
import threading

import numpy as np
import pytest
from analytic_demos import make_demos
from hostile_helpers import cli, example_copy

from skilldsl.demos import Trajectory, load_demo, save_demo
from skilldsl.errors import DemoError, SkillError, UserError
from skilldsl.geometry import Pose
from skilldsl.skills.folder import Skill

HEADER = "t,x,y,z,qx,qy,qz,qw,gripper\n"


def _csv(times) -> str:
    return HEADER + "".join(f"{float(t)!r},0.3,0.0,0.3,1,0,0,0,1\n" for t in times)


@pytest.mark.parametrize("times, message", [
    (np.linspace(0, 50e-6, 10), "span 5e-05 s"),
    (np.linspace(0, 1e6, 10), r"span 1e\+06 s"),
], ids=["50-us", "1e6-s"])
def test_a_demonstration_spanning_too_little_or_too_much_time_is_refused(tmp_path, times, message):
    (tmp_path / "d.csv").write_text(_csv(times))
    with pytest.raises(DemoError, match=message) as caught:
        load_demo(tmp_path / "d.csv")
    assert str(caught.value).startswith(f"{tmp_path / 'd.csv'}:11: error:")


def test_a_demonstration_shorter_than_a_few_steps_is_not_learned_from(skill_writer):
    short = make_demos(1)[0]
    t = short.t * (0.05 / short.t[-1])  # 50 ms: 2.5 steps of dt = 0.02 s
    folder = skill_writer("short", [Trajectory(t, short.position, short.quaternion, short.gripper)],
                          "encoder: dmp\n")
    with pytest.raises(UserError, match="less than 5 steps"):
        Skill.load(folder).train("dmp")
    assert not (folder / "models" / "dmp.npz").exists()


def test_a_utf8_bom_csv_as_spreadsheets_save_it_is_accepted(tmp_path):
    path = tmp_path / "d.csv"
    save_demo(make_demos(1)[0], path)
    path.write_bytes(b"\xef\xbb\xbf" + path.read_bytes())
    assert len(load_demo(path).t) == len(make_demos(1)[0].t)


def _run_with_timeout(function, seconds=20):
    """function()'s exception or None; fails the test if it does not return in ``seconds`` (a hang)."""
    outcome = {}

    def target():
        try:
            function()
        except BaseException as error:  # noqa: BLE001 - handed to the test
            outcome["error"] = error

    thread = threading.Thread(target=target, daemon=True)
    thread.start()
    thread.join(seconds)
    assert not thread.is_alive(), "blocked"
    return outcome.get("error")


def test_a_fifo_demonstration_or_task_is_refused_without_blocking(tmp_path, skill_dir):
    os.mkfifo(skill_dir / "demos" / "zz_fifo.csv")
    error = _run_with_timeout(lambda: Skill.load(skill_dir).train("dmp"))
    assert isinstance(error, DemoError) and "not a regular file" in str(error)
    os.mkfifo(tmp_path / "pipe.task")
    from skilldsl.lang.loader import check_file

    diagnostics = []
    assert _run_with_timeout(lambda: diagnostics.extend(check_file(tmp_path / "pipe.task"))) is None
    assert "not a regular file" in diagnostics[0].message


def test_a_folder_named_like_a_demonstration_is_a_clear_error(skill_dir, capsys):
    (skill_dir / "demos" / "x.csv").mkdir()
    outcome = cli(capsys, "train", skill_dir, "--encoder", "dmp")
    assert outcome.code == 2 and "x.csv: error: demonstration file is a directory" in outcome.err


def test_yaml_aliases_in_skill_yaml_are_refused(skill_writer):
    laughs = "encoder: dmp\nencoders:\n  dmp: &a {n_basis: 10}\n  rdmp: *a\n"
    folder = skill_writer("laughs", yaml_text=laughs)
    with pytest.raises(SkillError, match="anchors and aliases") as caught:
        Skill.load(folder)
    assert ":4:" in str(caught.value)


def test_yaml_aliases_in_a_scene_file_are_refused(tmp_path, capsys, monkeypatch):
    folder = example_copy(tmp_path)
    monkeypatch.chdir(folder)
    (folder / "bomb.yaml").write_text("a: &a [1, 1, 1, 1, 1, 1, 1, 1, 1]\nb: &b [*a, *a, *a, *a, *a, *a]\n"
                                      "markers: {}\n")
    outcome = cli(capsys, "run", "sequence.task", "--robot", "kinematic", "--scene", "bomb.yaml")
    assert outcome.code == 2 and "aliases" in outcome.err


@pytest.mark.parametrize("setting, message", [
    ("n_basis=100000000", "encoder 'dmp': n_basis must be an integer between 1 and 10000"),
    ("dt=1e-7", "encoder 'dmp': dt must be a number between 0.0001 and 1"),
], ids=["n_basis", "dt"])
def test_unbounded_hyperparameters_are_refused_before_fitting(skill_dir, capsys, setting, message):
    outcome = cli(capsys, "train", skill_dir, "--encoder", "dmp", "--set", setting)
    assert outcome.code == 2 and message in outcome.err


@pytest.mark.parametrize("call, message", [
    ("duration = 0 s", "must be positive"),
    ("dt = 0 s", "must be between"),
    ("dt = 1e-7 s", "must be between"),
    ("duration = 1e7 s", "at most 3600 s"),
], ids=["duration-0", "dt-0", "dt-1e-7", "duration-1e7"])
def test_per_call_timing_out_of_bounds_is_found_by_check_not_replaced_by_defaults(tmp_path, capsys, monkeypatch,
                                                                                  call, message):
    folder = example_copy(tmp_path)
    monkeypatch.chdir(folder)
    task = (folder / "sequence.task").read_text().replace("skill reach(goal", f"skill reach({call}, goal")
    (folder / "t.task").write_text(task)
    outcome = cli(capsys, "check", "t.task")
    assert outcome.code == 2 and message in outcome.err
    assert cli(capsys, "run", "t.task", "--robot", "kinematic", "--scene", "scene.yaml").code == 2


@pytest.mark.parametrize("value, message", [("0", "duration must be positive"), ("1e7", "at most 3600 s")])
def test_per_call_timing_known_only_at_run_time_fails_the_skill(tmp_path, capsys, monkeypatch, value, message):
    folder = example_copy(tmp_path)
    monkeypatch.chdir(folder)
    task = (folder / "sequence.task").read_text().replace("marker box = 2", "marker box = 2\nparam d: number = 2")
    (folder / "t.task").write_text(task.replace("skill reach(goal", "skill reach(duration = d, goal"))
    outcome = cli(capsys, "run", "t.task", "--robot", "kinematic", "--scene", "scene.yaml", "--param", f"d={value}")
    assert outcome.code == 1 and message in outcome.out


def test_generate_refuses_zero_duration_and_dt_directly(tmp_path):
    folder = example_copy(tmp_path) / "skills" / "reach"
    skill = Skill.load(folder)
    start, goal = Pose([0.3, 0.0, 0.3], [1, 0, 0, 0]), Pose([0.4, 0.0, 0.2], [1, 0, 0, 0])
    for kwargs in ({"duration": 0.0}, {"dt": 0.0}):
        with pytest.raises(UserError):
            skill.generate(start, goal, **kwargs)


def test_tick_hz_out_of_bounds_is_invalid_input(tmp_path, capsys, monkeypatch):
    folder = example_copy(tmp_path)
    monkeypatch.chdir(folder)
    for value in ("inf", "1e-9", "0", "nan"):
        outcome = cli(capsys, "run", "sequence.task", "--robot", "kinematic", "--tick-hz", value)
        assert outcome.code == 2, value
    assert cli(capsys, "run", "sequence.task", "--robot", "kinematic", "--max-time", "inf").code == 2




@pytest.mark.parametrize("text", ["grasp_radius: abc\n", f"grasp_radius: {'9' * 5000}\n",
                                  f"markers: {{1: {{position: [{'9' * 400}, 0, 0]}}}}\n"],
                         ids=["text-radius", "5000-digit-radius", "400-digit-position"])
def test_scene_values_of_the_wrong_type_or_size_are_user_errors(tmp_path, text):
    from skilldsl.robot.kinematic import KinematicRobot

    (tmp_path / "scene.yaml").write_text(text)
    with pytest.raises(UserError):
        KinematicRobot(tmp_path / "scene.yaml")


def test_a_path_too_long_for_the_os_is_a_diagnostic(tmp_path):
    from skilldsl.lang.loader import check_file

    (tmp_path / "t.task").write_text(f'task t\nskill s {{ path: "{"9" * 400}/reach" }}\ntree {{ wait(1 s) }}\n')
    assert "not found" in check_file(tmp_path / "t.task")[0].message


@pytest.mark.parametrize("entry", ["{position: [0.4, 0, 0], 0: 1}", "{position: [0.4, 0, 0], width: wide}"],
                         ids=["number-key", "text-width"])
def test_scene_marker_entries_found_by_the_fuzz_are_user_errors(tmp_path, entry):
    from skilldsl.robot.kinematic import KinematicRobot

    (tmp_path / "scene.yaml").write_text(f"markers:\n  1: {entry}\n")
    with pytest.raises(UserError):
        KinematicRobot(tmp_path / "scene.yaml")


@pytest.mark.parametrize("entry, message", [
    ("{name: c, kind: cup, xy: [0.3, 0.1], particles: 100000000}", "2:51: error: objects[0].particles: 100000000 is "
                                                                   "greater than the maximum"),
    ("{name: c, kind: cup, xy: [0.3], particles: 2}", "2:28: error: objects[0].xy: [0.3] is too short"),
    ("{name: c, kind: cup, xy: [0.3, nan]}", "2:34: error: objects[0].xy[1]: 'nan' is not of type 'number'"),
    ("{name: c, xy: [0.3, 0.1]}", "2:3: error: objects[0]: 'kind' is missing"),
])
def test_pybullet_scene_sizes_and_shapes_are_checked_before_building(tmp_path, capsys, entry, message):
    # the scene file's schema bounds sizes (a hundred million particles would be as many bodies) and shapes,
    # at the offending entry's line and column, before anything is built
    (tmp_path / "scene.yaml").write_text(f"objects:\n- {entry}\n")
    (tmp_path / "t.task").write_text("task t\ntree { wait(0.1 s) }\n")
    out = cli(capsys, "run", tmp_path / "t.task", "--scene", tmp_path / "scene.yaml")
    assert out.code == 2 and f"scene.yaml:{message}" in out.err and "Traceback" not in out.err
