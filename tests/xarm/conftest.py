"""Stand-ins of the xArm controller for the tests: each on its own loopback address (all of 127.0.0.0/8 is
loopback on Linux), so that tests never collide on the SDK's fixed ports. The SDK is the extra
skilldsl[xarm], part of [test]."""

from __future__ import annotations

import itertools
import os

import pytest
from xarm_standins import AWAY_FROM_HOME

from skilldsl.xarm.controller import KinematicArm, SimulatedController
from skilldsl.xarm.standin import XArmStandIn

_ADDRESSES = (f"127.0.{(os.getpid() % 200) + 20}.{n}" for n in itertools.count(2))


@pytest.fixture
def standin_factory():
    started = []

    def start(q0=AWAY_FROM_HOME, **settings) -> XArmStandIn:
        for _ in range(20):
            standin = XArmStandIn(next(_ADDRESSES), SimulatedController(KinematicArm(None, q0)), **settings)
            try:
                started.append(standin.start())
                return standin
            except OSError:
                standin.controller.close()
        raise RuntimeError("no free loopback address for a stand-in")

    yield start
    for standin in started:
        standin.stop()
        standin.controller.close()


@pytest.fixture
def standin(standin_factory):
    return standin_factory()
