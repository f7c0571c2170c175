"""Headless Chromium for the live page's tests, as for the replay page's (tests/headless_chromium.py)."""

from __future__ import annotations

import headless_chromium
import pytest

headless_chromium.require()


@pytest.fixture(scope="session")
def browser():
    driver = headless_chromium.start()
    yield driver
    driver.quit()
