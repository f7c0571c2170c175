"""Headless Chromium (as for the replay page's tests, tests/replay/test_browser.py) and runs served live, each
ticking in a thread of its own while the test drives the page."""

from __future__ import annotations

import os
import shutil
import threading
import time
from pathlib import Path

import pytest

import skilldsl
from skilldsl import api

webdriver = pytest.importorskip("selenium.webdriver")
CHROMIUM, DRIVER = shutil.which("chromium"), shutil.which("chromedriver")
if (CHROMIUM is None or DRIVER is None) and not os.environ.get("CI"):
    pytest.skip("headless Chromium (Debian's chromium and chromium-driver) is not installed",
                allow_module_level=True)

#: the flags of a quiet, headless Chromium that reaches nothing but the page it is sent to
FLAGS = ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
         "--disable-background-networking", "--disable-background-timer-throttling",
         "--disable-renderer-backgrounding", "--disable-backgrounding-occluded-windows", "--window-size=1400,900")


@pytest.fixture(scope="session")
def browser():
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    for flag in FLAGS:
        options.add_argument(flag)
    options.binary_location = CHROMIUM
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(options=options, service=Service(DRIVER))
    yield driver
    driver.quit()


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
