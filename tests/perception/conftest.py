"""Fixtures of the perception tests (the cell itself is built in perception_scene.py)."""

from perception_scene import cell  # noqa: F401  (re-exported as a fixture)
