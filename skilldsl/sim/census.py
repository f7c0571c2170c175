"""What PyBullet holds in this process: the connected clients and, per client, its bodies, constraints and
textures. For checks that long campaigns leak nothing (``benchmarks/bench_soak.py``, tests/reliability):
an episode builds its own clients and must leave none behind, and every episode's world must hold as much
as the first one's."""

from __future__ import annotations

from dataclasses import dataclass

import pybullet as p

from skilldsl.sim.markers import marker_texture_path

#: client ids looked at for connected clients (PyBullet numbers them from 0 and reuses freed ones)
MAX_CLIENT_ID = 64


@dataclass(frozen=True)
class ClientCensus:
    """One client's ``bodies``, ``constraints`` and ``textures`` (the textures loaded so far: PyBullet numbers
    a client's textures from 0, so the id the next one gets is their count)."""

    bodies: int
    constraints: int
    textures: int


def connected_clients() -> list[int]:
    """The ids of the PyBullet clients this process has connected and not disconnected."""
    return [client for client in range(MAX_CLIENT_ID)
            if p.getConnectionInfo(physicsClientId=client).get("isConnected")]


def census(client: int) -> ClientCensus:
    """What client ``client`` holds now (loading a texture to count them: call it when the world is done with)."""
    textures = p.loadTexture(str(marker_texture_path(0)), physicsClientId=client)
    return ClientCensus(p.getNumBodies(physicsClientId=client), p.getNumConstraints(physicsClientId=client),
                        textures)


def fresh_client_census() -> ClientCensus:
    """The census of a client connected just for it: a texture or body that outlived its client would show."""
    client = p.connect(p.DIRECT)
    try:
        return census(client)
    finally:
        p.disconnect(physicsClientId=client)
