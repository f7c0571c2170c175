"""Headless Chromium through selenium for the pages' browser tests (the replay page, the live page).

Chromium and its driver come from Debian (``apt-get install chromium chromium-driver``; .ci/run installs them).
Without them the tests are skipped on a developer's machine and fail in CI (:func:`require`).
"""

from __future__ import annotations

import os
import shutil

import pytest

CHROMIUM, DRIVER = shutil.which("chromium"), shutil.which("chromedriver")
#: a quiet headless Chromium that reaches nothing but the pages it is sent to, and keeps background tabs running
FLAGS = ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
         "--disable-background-networking", "--disable-background-timer-throttling",
         "--disable-renderer-backgrounding", "--disable-backgrounding-occluded-windows", "--window-size=1400,900")


def require():
    """selenium's webdriver module; skips the calling test module where Chromium is missing outside CI."""
    webdriver = pytest.importorskip("selenium.webdriver")
    if (CHROMIUM is None or DRIVER is None) and not os.environ.get("CI"):
        pytest.skip("headless Chromium (Debian's chromium and chromium-driver) is not installed",
                    allow_module_level=True)
    return webdriver


def start():
    """A new headless Chromium with its console log kept (``driver.get_log("browser")``)."""
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    for flag in FLAGS:
        options.add_argument(flag)
    options.binary_location = CHROMIUM
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    return webdriver.Chrome(options=options, service=Service(DRIVER))
