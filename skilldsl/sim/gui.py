"""The PyBullet window as an input and a display: its keyboard and the lines and text drawn in it.

:class:`Keyboard` reads the keys held and pressed in the window (``pybullet.getKeyboardEvents``) by name
(``"w"``, ``"space"``, ``"up"``, ...); :class:`Drawing` puts debug lines and text in the window and takes them
away again. In a DIRECT client both work and do nothing (no window: no keys, nothing drawn), so that the code
that uses them is the same with and without a window.
"""

from __future__ import annotations

import numpy as np
import pybullet as p

#: key names -> PyBullet key codes (letters and digits are their ASCII codes)
SPECIAL_KEYS = {"space": p.B3G_SPACE, "backspace": p.B3G_BACKSPACE, "delete": p.B3G_DELETE,
                "return": p.B3G_RETURN, "up": p.B3G_UP_ARROW, "down": p.B3G_DOWN_ARROW, "left": p.B3G_LEFT_ARROW,
                "right": p.B3G_RIGHT_ARROW, "page_up": p.B3G_PAGE_UP, "page_down": p.B3G_PAGE_DOWN,
                "shift": p.B3G_SHIFT}
_NAMES = {code: name for name, code in SPECIAL_KEYS.items()}


def key_name(code: int) -> str | None:
    """The name of PyBullet key ``code`` (None for a key without one)."""
    if code in _NAMES:
        return _NAMES[code]
    if 32 < code < 127:
        return chr(code).lower()
    return None


def key_names() -> tuple[str, ...]:
    """Every key name :class:`Keyboard` reports."""
    return (*SPECIAL_KEYS, *(chr(c) for c in range(33, 127) if not chr(c).isupper()))


class Keyboard:
    """The keys of the window of ``robot`` (a :class:`~skilldsl.sim.robot.PyBulletRobot`): held now, and pressed
    since the last :meth:`read`."""

    def __init__(self, robot):
        world = robot.world
        self.client = world.client
        if world.config.gui:    # the window's own shortcuts (w: wireframe, g: grid ...) would fight the keys
            p.configureDebugVisualizer(p.COV_ENABLE_KEYBOARD_SHORTCUTS, 0, physicsClientId=self.client)

    def read(self) -> tuple[frozenset[str], frozenset[str]]:
        """(keys held, keys pressed since the last read), by name."""
        held, pressed = set(), set()
        for code, state in p.getKeyboardEvents(physicsClientId=self.client).items():
            name = key_name(code)
            if name is None:
                continue
            if state & p.KEY_IS_DOWN:
                held.add(name)
            if state & p.KEY_WAS_TRIGGERED:
                pressed.add(name)
        return frozenset(held), frozenset(pressed)


class Drawing:
    """Debug lines and text in the window of ``robot``; every item is remembered until it is removed."""

    def __init__(self, robot):
        world = robot.world
        self.client = world.client
        self.gui = world.config.gui
        self.items: list[int] = []

    def path(self, points: np.ndarray, colour, width: float = 2.0) -> list[int]:
        """A polyline through ``points`` (N, 3) [m]; its item ids."""
        ids = [p.addUserDebugLine(a.tolist(), b.tolist(), list(colour), width, physicsClientId=self.client)
               for a, b in zip(points[:-1], points[1:], strict=True)]
        return self._keep(ids)

    def text(self, text: str, at, colour, size: float = 1.3, replace: int | None = None) -> int:
        """``text`` at ``at`` [m] (replacing item ``replace``, if given); its item id."""
        options = {"replaceItemUniqueId": replace} if replace is not None and replace >= 0 else {}
        item = p.addUserDebugText(text, list(at), list(colour), size, physicsClientId=self.client, **options)
        return self._keep([item])[0] if replace is None or replace < 0 else item

    def remove(self, ids) -> None:
        for item in ids:
            if item >= 0:
                p.removeUserDebugItem(item, physicsClientId=self.client)
            if item in self.items:
                self.items.remove(item)

    def look_at(self, target, distance: float = 1.1, yaw_deg: float = 50.0, pitch_deg: float = -35.0) -> None:
        """Point the window's camera at ``target`` [m]."""
        if self.gui:
            p.resetDebugVisualizerCamera(distance, yaw_deg, pitch_deg, list(target), physicsClientId=self.client)

    def _keep(self, ids: list[int]) -> list[int]:
        self.items += [i for i in ids if i >= 0]
        return ids
