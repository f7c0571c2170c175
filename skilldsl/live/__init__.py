"""Watching and steering a run while it happens (``skilldsl run --live``, ``skilldsl eval --live``).

The replay page (:mod:`skilldsl.replay.page`), fed live over a WebSocket on loopback: :mod:`~skilldsl.live.feed`
gathers the run in the loop's thread, :mod:`~skilldsl.live.server` serves it to any number of viewers without
ever making the run wait, :mod:`~skilldsl.live.run` ties a run's feed, server and
:class:`~skilldsl.runtime.control.RunController` together, :mod:`~skilldsl.live.campaign` serves a campaign's
progress. Needs the ``live`` extra (``pip install 'skilldsl[live]'``: websockets).
"""

from skilldsl.live.feed import RunFeed
from skilldsl.live.run import LiveRun
from skilldsl.live.server import LiveServer

__all__ = ["LiveRun", "LiveServer", "RunFeed"]
