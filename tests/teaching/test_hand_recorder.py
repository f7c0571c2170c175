"""Teaching by hand (``skilldsl demos record``): the recorder driven by input scripts, as a person at the window
would drive it with keys, on the simulated cell without a window."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from skilldsl.demos import load_demo
from skilldsl.errors import UserError
from skilldsl.sim import PyBulletRobot
from skilldsl.teaching.inputs import Inputs, ScriptEvent, ScriptInput, SpaceMouseInput, load_script
from skilldsl.teaching.recorder import Recorder, RecorderSettings


class FakeDrawing:
    """Stands in for the window's :class:`skilldsl.sim.gui.Drawing` (a DIRECT client draws nothing)."""

    def __init__(self):
        self.lines, self.removed, self.texts, self._next = [], [], [], 0

    def path(self, points, colour, width=2.0):
        ids = list(range(self._next, self._next + len(points) - 1))
        self._next += len(ids)
        self.lines += [(i, tuple(colour)) for i in ids]
        return ids

    def text(self, text, at, colour, size=1.3, replace=None):
        self.texts.append(text)
        return 0

    def remove(self, ids):
        self.removed += list(ids)


def _record(tmp_path, events, drawing=None, **settings):
    folder = tmp_path / "demos"
    folder.mkdir(exist_ok=True)
    with PyBulletRobot(None, seed=0) as robot:
        start = robot.tcp_pose()
        recorder = Recorder(robot, ScriptInput(events), folder, drawing, RecorderSettings(**settings))
        saved = recorder.run()
    return start, saved, recorder


def test_a_held_key_moves_the_tcp_at_the_set_speed_and_the_gripper_key_closes_the_gripper(tmp_path):
    events = [ScriptEvent(0.0, press="space"), ScriptEvent(0.1, hold="f", duration=1.0),   # down, 0.1 m/s
              ScriptEvent(1.3, press="g"), ScriptEvent(2.2, press="space")]
    start, (path,), _ = _record(tmp_path, events)
    demo = load_demo(path)
    assert path.name == "recorded_01.csv"
    assert np.allclose(np.diff(demo.t), 0.02) and demo.t[0] == 0.0 and 2.1 < demo.duration < 2.25
    moved = demo.position[-1] - start.position
    assert moved[2] == pytest.approx(-0.10, abs=0.01)               # 1 s at 0.1 m/s
    assert np.abs(moved[:2]).max() < 0.003                          # and nowhere else
    assert demo.gripper[0] == 1.0 and demo.gripper[-1] == 0.0
    closing = np.nonzero((demo.gripper < 1.0) & (demo.gripper > 0.0))[0]
    assert 20 <= len(closing) <= 26                                 # ramped over the 0.5 s stroke


def test_saving_never_overwrites_and_discarded_or_too_short_recordings_are_not_saved(tmp_path):
    folder = tmp_path / "demos"
    folder.mkdir()
    (folder / "recorded_01.csv").write_text("a person's earlier demonstration\n")
    events = [ScriptEvent(0.0, press="space"), ScriptEvent(0.1, hold="a", duration=0.5), ScriptEvent(0.8, press="x"),
              ScriptEvent(1.0, press="space"), ScriptEvent(1.05, press="space"),          # 3 samples: too short
              ScriptEvent(1.2, press="space"), ScriptEvent(1.3, hold="a", duration=0.5),
              ScriptEvent(2.0, press="space")]
    drawing = FakeDrawing()
    _, saved, recorder = _record(tmp_path, events, drawing)
    assert [p.name for p in saved] == ["recorded_02.csv"] and recorder.discarded == 1
    assert (folder / "recorded_01.csv").read_text() == "a person's earlier demonstration\n"
    assert sorted(p.name for p in folder.iterdir()) == ["recorded_01.csv", "recorded_02.csv"]
    # shown in the window: red while recording (the thrown-away path's removed), green once saved
    red = {i for i, colour in drawing.lines if colour[0] > 0.5}
    green = {i for i, colour in drawing.lines if colour[1] > 0.5}
    assert red and green and red <= set(drawing.removed) and not green & set(drawing.removed)


def test_the_same_script_records_the_same_demonstration(tmp_path):
    events = [ScriptEvent(0.0, press="space"), ScriptEvent(0.1, axes=(0.0, 0.6, -0.4, 0.0, 0.0, 0.5), duration=1.0),
              ScriptEvent(1.4, press="space")]
    (tmp_path / "a").mkdir(), (tmp_path / "b").mkdir()
    (a,), (b,) = _record(tmp_path / "a", events)[1], _record(tmp_path / "b", events)[1]
    assert a.read_bytes() == b.read_bytes()


def test_script_events_fire_once_and_sources_merge():
    script = ScriptInput([ScriptEvent(0.5, press="g"), ScriptEvent(0.2, hold="w", duration=0.5),
                          ScriptEvent(0.0, axes=(1.0, 0, 0, 0, 0, 0), duration=1.0)], end=2.0)
    other = ScriptInput([ScriptEvent(0.0, axes=(0.5, 0, 0, 0, 0.25, 0), duration=3.0)])
    both = Inputs([script, other])
    states = {t: both.poll(t) for t in (0.1, 0.5, 0.52, 0.8, 2.0)}
    assert states[0.1].held == frozenset() and states[0.5].held == {"w"} and states[0.8].held == frozenset()
    assert states[0.5].pressed == {"g"} and states[0.52].pressed == frozenset()
    assert states[0.1].axes[0] == 1.0 and states[0.1].axes[4] == 0.25          # added, then clipped to [-1, 1]
    assert not states[0.8].over and states[2.0].over


def test_a_spacemouse_maps_its_axes_and_its_buttons_press_once():
    class State:
        def __init__(self, x=0.0, yaw=0.0, buttons=(0, 0)):
            self.x, self.y, self.z, self.roll, self.pitch, self.yaw, self.buttons = x, 0.0, 0.0, 0.0, 0.0, yaw, buttons

    class Device:
        states = iter([State(0.5, -2.0, (1, 0)), State(0.5, 0.0, (1, 1)), State()])

        def read(self):
            return next(self.states)

    mouse = SpaceMouseInput(Device())
    first, second, third = (mouse.poll(t) for t in (0.0, 0.02, 0.04))
    assert first.axes.tolist() == [0.5, 0, 0, 0, 0, -1.0] and first.pressed == {"space"}
    assert second.pressed == {"g"} and third.pressed == frozenset() and not third.axes.any()


def test_an_input_script_with_an_unknown_key_is_a_located_error(tmp_path):
    script = tmp_path / "script.yaml"
    script.write_text("events:\n  - {at: 0.0, press: space}\n  - {at: 1.0, hold: ww, for: 1.0}\n")
    with pytest.raises(UserError) as error:
        load_script(script)
    assert (error.value.line, error.value.column) == (3, 21) and "unknown key 'ww'" in error.value.message
    script.write_text("events:\n  - {at: 0.0, hold: w}\n")
    with pytest.raises(UserError, match="need 'for'"):
        load_script(script)


def test_demos_record_with_a_script_saves_into_the_skill_folder(tmp_path):
    script = tmp_path / "script.yaml"
    script.write_text("events:\n  - {at: 0.0, press: space}\n  - {at: 0.1, hold: r, for: 0.5}\n"
                      "  - {at: 0.8, press: space}\n")
    done = subprocess.run([sys.executable, "-m", "skilldsl.cli", "demos", "record", "stack", "--scene", "empty",
                           "--script", str(script)], capture_output=True, text=True, cwd=tmp_path, timeout=120)
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "skills" / "stack" / "demos" / "recorded_01.csv").is_file()
    assert "1 demonstration saved" in done.stdout
    window = subprocess.run([sys.executable, "-m", "skilldsl.cli", "demos", "record", "stack", "--scene", "empty"],
                            capture_output=True, text=True, cwd=tmp_path, timeout=60, env={"PATH": "/usr/bin"})
    assert window.returncode == 2 and "no display" in window.stderr and "Traceback" not in window.stderr
