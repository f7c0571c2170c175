"""Teaching by hand: a person drives the TCP and the gripper, and every demonstration is saved as it ends.

:class:`Recorder` reads one :class:`~skilldsl.teaching.inputs.InputSource` (the PyBullet window's keyboard, a
SpaceMouse, an input script, or several) at the recording rate, turns it into a motion of a *hand target* -- the
pose the person is steering -- and has the robot follow the target with short motions
(:meth:`~skilldsl.robot.base.Robot.execute`, so the cell's safety checks apply: a refused motion leaves the
target where the arm is). The keys (:data:`KEYS`)::

    w / s, a / d, r / f      +x / -x, +y / -y, +z / -z (also the arrow keys, page up / page down)
    i / k, j / l, u / o      turn about +x / -x, +y / -y, +z / -z (base axes, about the TCP)
    g                        open / close the gripper
    space                    start recording; again: stop and save
    x, backspace             throw away the recording under way
    + / -                    faster / slower (x1.5 per press)
    q                        quit

While recording, the path is drawn in the window in red; a saved demonstration stays drawn in green. Saving
never overwrites: each demonstration is the next ``recorded_NN.csv`` of the folder (``demos generate`` replaces
only its own ``demo_NN.csv``).
"""

from __future__ import annotations

import logging
import re
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from skilldsl.demos import Trajectory, save_demo
from skilldsl.demos.io import MIN_SAMPLES
from skilldsl.geometry import Pose
from skilldsl.teaching.inputs import InputSource

log = logging.getLogger(__name__)
#: key -> (axis 0..5, sign): translation along, rotation about the base x, y, z axes
KEYS = {"w": (0, 1), "s": (0, -1), "a": (1, 1), "d": (1, -1), "r": (2, 1), "f": (2, -1),
        "up": (0, 1), "down": (0, -1), "left": (1, 1), "right": (1, -1), "page_up": (2, 1), "page_down": (2, -1),
        "i": (3, 1), "k": (3, -1), "j": (4, 1), "l": (4, -1), "u": (5, 1), "o": (5, -1)}
START_STOP, GRIPPER, QUIT = "space", "g", "q"
DISCARD = ("x", "backspace")
FASTER, SLOWER = ("+", "="), ("-",)
RECORDED = re.compile(r"recorded_(\d+)\.csv")
RED, GREEN, WHITE = (0.9, 0.1, 0.1), (0.1, 0.7, 0.2), (1.0, 1.0, 1.0)
#: refusals of the arm's motions closer together than this [s] are reported once
REFUSAL_QUIET_S = 1.0


@dataclass(frozen=True)
class RecorderSettings:
    """Full-deflection speeds (``speed_m_s``, ``turn_deg_s``), the recording rate, how often the arm is sent a
    new motion and how long that motion takes, the gripper's stroke time, and whether to run at the pace of
    the wall clock (a person at the window) or as fast as possible (a script)."""

    speed_m_s: float = 0.10
    turn_deg_s: float = 45.0
    rate_hz: float = 50.0
    command_period_s: float = 0.1
    motion_s: float = 0.2
    gripper_stroke_s: float = 0.5
    realtime: bool = False


class Recorder:
    """Record demonstrations on ``robot`` from ``source`` into ``folder`` (see the module docstring).

    ``drawing``: a :class:`skilldsl.sim.gui.Drawing` of the robot's window (None: draw nothing).
    """

    def __init__(self, robot, source: InputSource, folder, drawing=None, settings: RecorderSettings | None = None):
        self.robot, self.source, self.folder, self.drawing = robot, source, Path(folder), drawing
        self.settings = settings or RecorderSettings()
        self.saved: list[Path] = []
        self.discarded = 0
        self._scale = 1.0
        self._opening = 1.0          # commanded: 1 open, 0 closed
        self._recorded_opening = 1.0  # what the recording says: the command, ramped at the gripper's speed
        self._samples: list | None = None
        self._red: list[int] = []
        self._status = -1
        self._refused_at = -np.inf

    # -- the loop -------------------------------------------------------------------------------------------
    def run(self, max_time: float | None = None) -> list[Path]:
        """Record until the input says quit or is over (or ``max_time`` [s] of robot time); the files saved."""
        robot, settings = self.robot, self.settings
        dt = 1.0 / settings.rate_hz
        every = max(1, int(round(settings.command_period_s / dt)))
        self._target = robot.tcp_pose()
        start_wall, t0, tick = time.monotonic(), robot.time, 0
        self._show("ready: space to record, q to quit")
        while True:
            now = robot.time - t0
            state = self.source.poll(now)
            if state.over or QUIT in state.pressed or (max_time is not None and now >= max_time):
                break
            self._commands(state.pressed)
            self._steer(state, dt)
            if tick % every == 0:
                self._follow()
            self._sample(now, dt)
            robot.advance(dt)
            tick += 1
            if settings.realtime:
                time.sleep(max(0.0, start_wall + (robot.time - t0) - time.monotonic()))
        if self._samples is not None:
            log.warning("the input ended while recording: that demonstration was not saved")
            self._drop()
        return self.saved

    def _commands(self, pressed: frozenset[str]) -> None:
        if START_STOP in pressed:
            if self._samples is None:
                self._samples = []
                self._show("recording: space to stop and save, x to throw away")
            else:
                self._save()
        if any(k in pressed for k in DISCARD) and self._samples is not None:
            self.discarded += 1
            log.info("recording thrown away")
            self._drop()
        if GRIPPER in pressed:
            self._opening = 0.0 if self._opening > 0.5 else 1.0
            self.robot.set_gripper(self._opening)
        if any(k in pressed for k in FASTER):
            self._scale *= 1.5
        if any(k in pressed for k in SLOWER):
            self._scale /= 1.5

    def _steer(self, state, dt: float) -> None:
        """Move the hand target by the twist the keys and axes ask for."""
        twist = np.array(state.axes, dtype=float)
        for key in state.held:
            if key in KEYS:
                axis, sign = KEYS[key]
                twist[axis] += sign
        twist = np.clip(twist, -1.0, 1.0) * self._scale
        if not np.any(twist):
            return
        step = twist[:3] * self.settings.speed_m_s * dt
        turn = twist[3:] * np.radians(self.settings.turn_deg_s) * dt
        target = self._target.translated(step, frame="world")
        if np.any(turn):
            from scipy.spatial.transform import Rotation

            target = Pose(target.position, (Rotation.from_rotvec(turn) * target.rotation).as_quat())
        self._target = target

    def _follow(self) -> None:
        """Send the arm a short motion from where it is to the hand target (nothing when it is there)."""
        from skilldsl.robot import MotionRefused

        robot = self.robot
        here = robot.tcp_pose()
        distance, angle = here.distance_to(self._target)
        if distance < 2e-4 and angle < 0.1:
            return
        try:
            robot.execute(_line(here, self._target, self.settings.motion_s, self._opening))
        except MotionRefused as refusal:
            self._target = here
            if robot.time - self._refused_at >= REFUSAL_QUIET_S:     # one message per held key, not per tick
                log.warning("%s", refusal)
                self._show(f"refused: {refusal}")
            self._refused_at = robot.time

    # -- recording ------------------------------------------------------------------------------------------
    def _sample(self, now: float, dt: float) -> None:
        step = dt / self.settings.gripper_stroke_s
        self._recorded_opening += float(np.clip(self._opening - self._recorded_opening, -step, step))
        if self._samples is None:
            return
        pose = self.robot.tcp_pose()
        self._samples.append((now, pose.position, pose.quaternion, self._recorded_opening))
        if self.drawing is not None and len(self._samples) % 10 == 0:
            points = np.array([s[1] for s in self._samples[-11:]])
            self._red += self.drawing.path(points, RED)

    def _save(self) -> None:
        samples, self._samples = self._samples, None
        if len(samples) < MIN_SAMPLES:
            log.warning("recording too short (%d samples, at least %d): not saved", len(samples), MIN_SAMPLES)
            self._drop(samples)
            return
        t, position, quaternion, gripper = (np.array(column) for column in zip(*samples, strict=True))
        demo = Trajectory(t - t[0], position, quaternion, gripper)
        path = next_recording_path(self.folder)
        save_demo(demo, path)
        self.saved.append(path)
        if self.drawing is not None:
            self.drawing.remove(self._red)
            self._red = []
            self.drawing.path(demo.position[::5], GREEN)
        print(f"saved {path}: {demo.duration:.1f} s, {len(demo)} samples")
        self._show("saved: space to record the next, q to quit")

    def _drop(self, samples=None) -> None:
        self._samples = None
        if self.drawing is not None:
            self.drawing.remove(self._red)
        self._red = []
        self._show("ready: space to record, q to quit")

    def _show(self, text: str) -> None:
        if self.drawing is not None:
            self._status = self.drawing.text(text, [0.3, -0.45, 0.55], WHITE, replace=self._status)


def next_recording_path(folder: Path) -> Path:
    """``folder/recorded_NN.csv`` with the first number after every recording already there."""
    numbers = [int(m.group(1)) for p in folder.glob("recorded_*.csv") if (m := RECORDED.fullmatch(p.name))]
    return folder / f"recorded_{max(numbers, default=0) + 1:02d}.csv"


def _line(start: Pose, goal: Pose, duration: float, opening: float, dt: float = 0.02) -> Trajectory:
    """A straight motion from ``start`` to ``goal`` at constant speed (SLERP orientation), the gripper held."""
    from scipy.spatial.transform import Rotation, Slerp

    t = np.arange(0.0, duration + 1e-9, dt)
    fraction = t / t[-1]
    position = start.position + fraction[:, None] * (goal.position - start.position)
    quaternion = Slerp([0.0, 1.0], Rotation.from_quat([start.quaternion, goal.quaternion]))(fraction).as_quat()
    return Trajectory(t, position, quaternion, np.full(len(t), opening))
