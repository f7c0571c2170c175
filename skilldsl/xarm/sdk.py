"""The UFACTORY xArm SDK (``xarm-python-sdk``, the optional extra ``skilldsl[xarm]``) as the driver uses it.

Only this module imports the SDK; a missing SDK is one clear message. :func:`controller_message` words a
controller error as the SDK's own table does (``ControllerError``: "Collision Caused Abnormal Current").

The SDK waits for replies inside bare ``except:`` blocks, which would swallow the KeyboardInterrupt that
Ctrl-C or SIGTERM raise while a call is waiting: the run would go on. :class:`SignalSafe` defers those two
signals while an SDK call runs (:func:`~skilldsl.interrupts.signals_deferred`) and raises them as soon as it
returns, so that the tree is halted and the arm stopped as anywhere else.
"""

from __future__ import annotations

import contextlib
import importlib
import sys

from skilldsl.errors import UserError
from skilldsl.interrupts import signals_deferred

INSTALL = "the xArm driver needs the xArm SDK: pip install 'skilldsl[xarm]'"


def sdk_module(name: str):
    """The SDK's module ``name`` (``xarm.wrapper``...); its import prints the SDK's version on stdout, which is
    skilldsl's results' (``--json``), so it goes to stderr. None when the SDK is not installed."""
    with contextlib.redirect_stdout(sys.stderr):
        try:
            return importlib.import_module(name)
        except ImportError:
            return None


def xarm_api_class():
    """``xarm.wrapper.XArmAPI``; a :class:`UserError` naming the extra when the SDK is not installed. The
    SDK's modules print to stderr from then on (its threads print as they connect, whenever that is)."""
    wrapper = sdk_module("xarm.wrapper")
    if wrapper is None:
        raise UserError(INSTALL)
    for name, module in list(sys.modules.items()):
        if name == "xarm" or name.startswith("xarm."):
            module.print = _print_to_stderr
    return wrapper.XArmAPI


def _print_to_stderr(*args, **kwargs) -> None:
    kwargs.setdefault("file", sys.stderr)
    print(*args, **kwargs)


def connect(address: str):
    """An SDK connection to the controller at ``address`` (joint angles in radians, the 100 Hz report of
    port 30003 for fresh joint angles and F/T readings); a :class:`UserError` when nothing answers."""
    api_class = xarm_api_class()
    try:
        api = api_class(address, is_radian=True, report_type="real")
    except Exception as error:    # the SDK raises bare Exceptions ("connect socket failed")
        raise UserError(f"cannot connect to the xArm controller at {address}: {error}") from None
    if not api.connected:
        raise UserError(f"cannot connect to the xArm controller at {address}")
    return SignalSafe(api)


class SignalSafe:
    """An SDK connection whose method calls run with Ctrl-C and SIGTERM deferred (see the module docstring);
    attributes read through unchanged."""

    def __init__(self, api) -> None:
        self._api = api

    def __getattr__(self, name: str):
        value = getattr(self._api, name)
        if not callable(value):
            return value

        def call(*args, **kwargs):
            with signals_deferred():
                return value(*args, **kwargs)

        return call


def controller_message(code: int) -> str:
    """The SDK's title of controller error ``code`` (its number when the SDK does not know it)."""
    codes = sdk_module("xarm.core.config.x_code")
    if codes is None:
        return f"controller error {code}"
    title = codes.ControllerError(code).title.get("en", "")
    return f"controller error {code}: {title}" if title else f"controller error {code}"


def sdk_joint_ranges(axis: int, device_type: int) -> list[tuple[float, float]] | None:
    """The SDK's joint ranges [rad] of an arm (``XCONF.Robot.JOINT_LIMITS``), or None when it has none."""
    config = sdk_module("xarm.core.config.x_config")
    if config is None:
        return None
    ranges = config.XCONF.Robot.JOINT_LIMITS.get(axis, {}).get(device_type)
    return [tuple(map(float, r)) for r in ranges] if ranges else None
