"""One run served live: its feed, its controller and its server together (``skilldsl run --live``).

    live = LiveRun(RunController(marked=True), port=0, wait=False).start()
    print(live.url)
    result = skilldsl.run_task(task, robot="pybullet", controller=live.controller, on_event=live.feed.on_event,
                               recorder=live.feed.attach)
    live.close()
"""

from __future__ import annotations

from typing import Any

from skilldsl.live.feed import RunFeed
from skilldsl.live.server import LiveServer
from skilldsl.replay.page import render_page
from skilldsl.runtime.control import RunController

#: commands of the page that take no node
_VERBS = ("pause", "step", "resume", "halt")


class LiveRun:
    """Serves a run on ``127.0.0.1:port`` (0: a free one) with ``controller`` taking the page's commands;
    ``wait``: the first tick waits until a viewer has connected."""

    def __init__(self, controller: RunController, port: int = 0, wait: bool = False) -> None:
        self.controller = controller
        self.feed = RunFeed()
        controller.listeners.append(self.feed.on_control)
        self.server = LiveServer(self.feed, self.page, port, commands=self.command)
        if wait:
            controller.before_start = self.server.wait_for_viewer

    @property
    def url(self) -> str:
        return self.server.url

    def start(self) -> LiveRun:
        self.server.start()
        return self

    def close(self) -> None:
        """The run is over: the viewers get its end, and their pages turn into its replay."""
        self.feed.close()
        self.server.close()

    def page(self) -> str:
        """The replay page, empty, told to connect: its first message is a snapshot of the run so far."""
        return render_page({"title": "live run", "outcome": "connecting", "duration": 0.0, "outline": [],
                            "events": [], "series": None, "wrist": [], "overview": [], "live": {"socket": "/ws"}})

    def command(self, message: dict[str, Any]) -> str | None:
        """A viewer's command -> the controller; returns what is wrong with it, or None."""
        verb, node = message.get("command"), message.get("node")
        if verb in _VERBS:
            getattr(self.controller, verb)()
            return None
        known = {entry["node"] for entry in (self.feed.events[0].get("tree", []) if self.feed.events else [])}
        if node is not None and node not in known:
            return f"no node {node!r} in the tree"
        try:
            if verb == "finish":
                self.controller.finish(node)
            elif verb == "break" and node is not None:
                self.controller.set_breakpoint(node, message.get("when", "before"), bool(message.get("on", True)))
            elif verb == "force" and node is not None:
                self.controller.force(node, message.get("status"), bool(message.get("once", False)))
            else:
                return f"unknown command {verb!r}" if verb not in ("break", "force") else f"{verb} needs a node"
        except ValueError as error:
            return str(error)
        return None
