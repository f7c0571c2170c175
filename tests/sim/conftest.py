"""Fixtures of the simulated-cell tests; makes tests/ (robot_contract.py) importable from this folder."""

import sys
from pathlib import Path

import pytest

_TESTS = str(Path(__file__).resolve().parents[1])
if _TESTS not in sys.path:
    sys.path.insert(0, _TESTS)


@pytest.fixture
def empty_robot():
    """A PyBulletRobot on an empty table, closed after the test."""
    from skilldsl.sim.robot import PyBulletRobot

    robot = PyBulletRobot(seed=0)
    yield robot
    robot.close()
