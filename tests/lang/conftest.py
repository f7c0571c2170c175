"""Fixtures for the task-language tests."""

from __future__ import annotations

import pytest
from lang_helpers import diagnostics


@pytest.fixture
def check(tmp_path):
    """check(text, syntax="task") -> every diagnostic of that task file."""
    def run(text: str, syntax: str = "task", name: str | None = None):
        return diagnostics(text, syntax, tmp_path, name)

    return run
