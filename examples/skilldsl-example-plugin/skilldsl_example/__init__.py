"""An example skilldsl plugin: what a task gets from ``import skilldsl_example``.

- ``action beep(times = N)``: answers at once, with "beep" N times as its message;
- ``condition within_reach(marker)``: perception puts the marker less than 0.8 m from the robot base;
- the motion encoder ``straight_line``, for skill folders and skill declarations.

``register`` names the leaves by reference (``"module:attribute"``): skilldsl imports them when a task runs,
so loading the plugin costs a ``skilldsl check`` nothing.
"""

from skilldsl_example.straight_line import StraightLine


def register(registry) -> None:
    """Called once by skilldsl (the ``skilldsl.plugins`` entry point of this package's pyproject.toml)."""
    registry.action("beep", {"times": "number"}, factory="skilldsl_example.leaves:Beep", long_running=False,
                    doc="beep a number of times (the action's message says how often)")
    registry.condition("within_reach", ("marker",), function="skilldsl_example.leaves:within_reach",
                       doc="the marker is less than 0.8 m from the robot base")
    registry.encoder(StraightLine)
