"""A worker that builds cell after cell keeps nothing of them: no PyBullet client left connected, no file handle,
no texture or body outliving its client, and no Python object (PyBullet keeps a reference to the mesh data it is
given; skilldsl gives it the same lists every time). benchmarks/bench_soak.py checks the same over 1,000 real
episodes, with the resident memory."""

from __future__ import annotations

import gc
import os

from skilldsl.scenes.study import random_scene
from skilldsl.sim import PyBulletRobot
from skilldsl.sim.census import census, connected_clients, fresh_client_census

BUILDS = 6


def _state() -> dict:
    gc.collect()
    return {"clients": tuple(connected_clients()), "fds": len(os.listdir("/proc/self/fd")),
            "fresh": fresh_client_census(), "lists": sum(1 for o in gc.get_objects() if type(o) is list)}


def test_building_and_closing_cells_leaves_nothing_behind():
    worlds = []
    for seed in range(2):   # the first builds fill caches (marker textures on disk, meshes, robot files)
        with PyBulletRobot(random_scene(seed)) as robot:
            robot.observe_markers()
    before = _state()
    for seed in range(2, 2 + BUILDS):
        with PyBulletRobot(random_scene(seed)) as robot:
            robot.observe_markers()
            worlds.append(census(robot.world.client))
    after = _state()
    assert after == before
    assert before["clients"] == () and before["fresh"].bodies == before["fresh"].textures == 0
    # every world held what its scene asked for, and the census saw it (a census of nothing would pass above)
    assert all(world.bodies > 5 and world.textures > 0 for world in worlds)
