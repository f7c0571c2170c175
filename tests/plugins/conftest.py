"""Plugins added by a test are gone after it: no other test sees their encoders, campaigns or names."""

from __future__ import annotations

import pytest

from skilldsl import plugins
from skilldsl.lang import registry


@pytest.fixture
def add_plugin():
    """``add_plugin(name, register)``, as :func:`skilldsl.plugins.add_plugin`, undone after the test; ``forget(name)``
    (its attribute) undoes a plugin the test loaded another way (a module beside a task file)."""
    names = []

    def add(name, register):
        names.append(name)
        plugins.add_plugin(name, register)

    add.forget = names.append
    yield add
    for name in names:
        plugins.remove_plugin(name)
        registry.unregister_plugin(name)
