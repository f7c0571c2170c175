"""What a person teaching by hand does, as one stream of input states: keys held and pressed, six axes.

The recorder (:mod:`skilldsl.teaching.recorder`) reads an :class:`InputSource` and nothing else, so the PyBullet
window's keyboard (:class:`KeyboardInput`), a 3Dconnexion SpaceMouse (:class:`SpaceMouseInput`, through
``pyspacemouse``) and an input script (:class:`ScriptInput`, a file of timed key and axis events: how the tests
and headless runs drive the recorder) share every other line. :class:`Inputs` merges several.

An input script (YAML, ``skilldsl/schema/record-script.schema.json``, docs/teaching.md)::

    events:                               # times [s] of robot time from the start
      - {at: 0.0, press: space}           # start recording
      - {at: 0.2, hold: w, for: 1.5}      # hold a key for 1.5 s (+x)
      - {at: 2.0, axes: [0, 0.5, 0, 0, 0, 0], for: 1.0}   # SpaceMouse-like axes in [-1, 1]
      - {at: 3.5, press: g}               # toggle the gripper
      - {at: 4.5, press: space}           # stop and save
    end: 5.0                              # when the script is over (default: 1 s after its last event)
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from skilldsl.errors import UserError

#: the six axes: translation along and rotation about the base x, y, z axes
AXES = 6
#: SpaceMouse buttons -> the keys they stand for (left: start/stop, right: gripper)
SPACEMOUSE_BUTTONS = ("space", "g")


@dataclass(frozen=True)
class InputState:
    """The input at one moment: ``held`` keys, keys ``pressed`` since the previous state, ``axes`` (6,) in
    [-1, 1], and whether the source is ``over`` (a script that ended; a closed window)."""

    held: frozenset[str] = frozenset()
    pressed: frozenset[str] = frozenset()
    axes: np.ndarray = field(default_factory=lambda: np.zeros(AXES))
    over: bool = False


class InputSource:
    """Anything the recorder can read: :meth:`poll` at robot time ``now`` [s] gives the input then."""

    def poll(self, now: float) -> InputState:
        raise NotImplementedError

    def close(self) -> None:
        """Release the device (nothing by default)."""


class KeyboardInput(InputSource):
    """The keyboard of the PyBullet window of ``robot``."""

    def __init__(self, robot):
        from skilldsl.sim.gui import Keyboard

        self.keyboard = Keyboard(robot)

    def poll(self, now: float) -> InputState:
        held, pressed = self.keyboard.read()
        return InputState(held, pressed)


class SpaceMouseInput(InputSource):
    """A SpaceMouse through ``pyspacemouse`` (``device``: what its ``open`` returns); the left button stands for
    ``space`` (start/stop), the right one for ``g`` (gripper). :meth:`find` opens the first one connected."""

    def __init__(self, device):
        self.device = device
        self._buttons: tuple[int, ...] = ()

    @classmethod
    def find(cls) -> SpaceMouseInput | None:
        """The first SpaceMouse connected, or None (no ``pyspacemouse`` installed, or no device)."""
        try:
            import pyspacemouse
        except ImportError:
            return None
        try:
            convention = getattr(pyspacemouse, "AxisConvention", None)
            options = {"axis_convention": convention.HID_Z_UP} if convention is not None else {}
            return cls(pyspacemouse.open(nonblocking=True, **options))
        except (RuntimeError, ValueError, OSError):
            return None

    def poll(self, now: float) -> InputState:
        state = self.device.read()
        axes = np.clip([state.x, state.y, state.z, state.roll, state.pitch, state.yaw], -1.0, 1.0)
        buttons = tuple(int(b) for b in state.buttons)
        pressed = frozenset(SPACEMOUSE_BUTTONS[i] for i, b in enumerate(buttons[:len(SPACEMOUSE_BUTTONS)])
                            if b and (i >= len(self._buttons) or not self._buttons[i]))
        self._buttons = buttons
        return InputState(frozenset(), pressed, np.asarray(axes, dtype=float))

    def close(self) -> None:
        close = getattr(self.device, "close", None)
        if callable(close):
            close()


@dataclass(frozen=True)
class ScriptEvent:
    """One event of an input script: at ``at`` [s], ``press`` a key, ``hold`` one for ``duration`` [s], or set
    the ``axes`` for ``duration``."""

    at: float
    press: str | None = None
    hold: str | None = None
    axes: tuple[float, ...] | None = None
    duration: float = 0.0


class ScriptInput(InputSource):
    """Timed key and axis events (see the module docstring), as if a person typed them."""

    def __init__(self, events: list[ScriptEvent], end: float | None = None):
        self.events = sorted(events, key=lambda e: e.at)
        last = max((e.at + e.duration for e in self.events), default=0.0)
        self.end = last + 1.0 if end is None else end
        self._next_press = 0
        self._presses = [e for e in self.events if e.press is not None]

    def poll(self, now: float) -> InputState:
        pressed = set()
        while self._next_press < len(self._presses) and self._presses[self._next_press].at <= now + 1e-9:
            pressed.add(self._presses[self._next_press].press)
            self._next_press += 1
        held = frozenset(e.hold for e in self.events if e.hold and e.at <= now + 1e-9 < e.at + e.duration)
        axes = np.zeros(AXES)
        for e in self.events:
            if e.axes is not None and e.at <= now + 1e-9 < e.at + e.duration:
                axes += e.axes
        return InputState(held, frozenset(pressed), np.clip(axes, -1.0, 1.0), over=now >= self.end)


def load_script(path) -> ScriptInput:
    """The input script ``path`` (located errors: :func:`skilldsl.files.datafile.load_checked`)."""
    from skilldsl.files.datafile import load_checked
    from skilldsl.sim.gui import key_names

    data, locator = load_checked(path, "record-script", "input script")
    known = set(key_names())
    events = []
    for index, item in enumerate(data["events"]):
        key = item.get("press") or item.get("hold")
        if key is not None and key not in known:
            raise locator.error(("events", index, "press" if "press" in item else "hold"),
                                f"unknown key {key!r} (keys are letters, digits and {', '.join(_special())})")
        if "for" not in item and ("hold" in item or "axes" in item):
            raise locator.error(("events", index), "'hold' and 'axes' need 'for': how long [s]")
        events.append(ScriptEvent(float(item["at"]), item.get("press"), item.get("hold"),
                                  tuple(float(v) for v in item["axes"]) if "axes" in item else None,
                                  float(item.get("for", 0.0))))
    end = data.get("end")
    if end is not None and events and end < max(e.at for e in events):
        raise locator.error(("end",), f"the script ends at {end:g} s, before its last event")
    return ScriptInput(events, None if end is None else float(end))


def _special() -> list[str]:
    from skilldsl.sim.gui import SPECIAL_KEYS

    return list(SPECIAL_KEYS)


class Inputs(InputSource):
    """Several sources as one: keys held or pressed in any, axes added (and clipped); over when any is."""

    def __init__(self, sources: list[InputSource]):
        if not sources:
            raise UserError("no input: a window's keyboard, a SpaceMouse or an input script is needed")
        self.sources = sources

    def poll(self, now: float) -> InputState:
        states = [s.poll(now) for s in self.sources]
        return InputState(frozenset().union(*(s.held for s in states)), frozenset().union(*(s.pressed for s in states)),
                          np.clip(sum(s.axes for s in states), -1.0, 1.0), any(s.over for s in states))

    def close(self) -> None:
        for source in self.sources:
            source.close()
