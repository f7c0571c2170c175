"""Runs served live for the browser tests, each ticking in a thread of its own while the test drives the page."""

from __future__ import annotations

import threading
import time
from pathlib import Path

import skilldsl
from skilldsl import api


class LiveThread:
    """``task`` run by ``run_task(**options)`` in a thread, served by ``live`` (a :class:`skilldsl.live.LiveRun`);
    :meth:`join` gives the result and closes the server."""

    def __init__(self, task, live, **options) -> None:
        self.live = live
        self.outcome: dict = {}

        def body():
            try:
                self.outcome["result"] = skilldsl.run_task(task, controller=live.controller,
                                                           on_event=live.feed.on_event, recorder=live.feed.attach,
                                                           **options)
            except BaseException as error:  # noqa: BLE001 - handed to the test by join()
                self.outcome["error"] = error

        self.thread = threading.Thread(target=body, daemon=True)
        self.thread.start()

    def join(self, timeout: float = 60.0):
        self.thread.join(timeout)
        assert not self.thread.is_alive(), "the run did not end"
        self.live.close()
        if "error" in self.outcome:
            raise self.outcome["error"]
        return self.outcome["result"]


def compiled(tmp_path: Path, text: str, name: str = "live.task"):
    path = tmp_path / name
    path.write_text(text)
    return api.compile(api.load_task(path))


def wait_for(condition, timeout: float = 20.0, what: str = "the page"):
    """Poll ``condition()`` until it is truthy; returns its value."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = condition()
        if value:
            return value
        time.sleep(0.05)
    raise AssertionError(f"timed out waiting for {what}")
