"""Fixtures of the simulated-cell tests; makes tests/ (robot_contract.py) importable from this folder."""

import sys
from pathlib import Path

import pytest

_TESTS = str(Path(__file__).resolve().parents[1])
if _TESTS not in sys.path:
    sys.path.insert(0, _TESTS)


@pytest.fixture
def empty_robot():
    """A PyBulletRobot on an empty table, its arm in the working configuration, closed after the test."""
    from sim_helpers import WORK_Q

    from skilldsl.sim.robot import PyBulletRobot

    robot = PyBulletRobot(seed=0, q0=WORK_Q)
    yield robot
    robot.close()
