"""A node that leaves a multi-node Ray cluster mid-campaign loses no finished episode.

The cluster (Ray's own ``cluster_utils.Cluster``, every process on this machine's loopback address) is a
head with no CPUs, so that every episode runs on the second node, which is killed while two episodes are
finished and two are running; a third node joins, and the two lost episodes run again there. The episodes
are :func:`fake_episodes.held` (cheap and deterministic; the real episodes' equality across backends is
tests/evaluation/test_ray_backend.py's), two of them held until the node is gone.
"""

from __future__ import annotations

import contextlib
import json
import threading
import time

import fake_episodes
import pytest

from skilldsl.evaluation import EpisodeSpec, run_campaign
from skilldsl.evaluation.ray_backend import LOCAL_NODE_ADDRESS, SESSION_OPTIONS, _loopback_only

ray = pytest.importorskip("ray")
from ray.cluster_utils import Cluster  # noqa: E402

#: logical CPUs of a worker node: every episode of the campaign runs at once, whatever the real core count
NODE_CPUS = 4
#: how long the test waits for any stage (Ray's processes start slowly on a busy 2-core machine)
PATIENCE = 180.0


@contextlib.contextmanager
def cluster_with_a_worker_node():
    """A head node without CPUs and one worker node; this process connected as the driver."""
    with _loopback_only(ray):
        cluster = Cluster(initialize_head=True, head_node_args={"num_cpus": 0, "node_ip_address": LOCAL_NODE_ADDRESS,
                                                                "include_dashboard": False})
        try:
            worker = cluster.add_node(num_cpus=NODE_CPUS, node_ip_address=LOCAL_NODE_ADDRESS)
            ray.init(address=cluster.address, **SESSION_OPTIONS)
            try:
                yield cluster, worker
            finally:
                ray.shutdown()
        finally:
            cluster.shutdown()


def _lines(path) -> list[str]:
    return path.read_text().splitlines() if path.exists() else []


def _wait_for(condition, what: str) -> None:
    deadline = time.monotonic() + PATIENCE
    while not condition():
        if time.monotonic() > deadline:
            raise TimeoutError(f"waited {PATIENCE:.0f} s for {what}")
        time.sleep(0.1)


def test_a_node_that_leaves_mid_campaign_loses_no_finished_episode(tmp_path):
    release, runs, results = tmp_path / "release", tmp_path / "runs", tmp_path / "results.jsonl"
    specs = [EpisodeSpec("fake", encoder="enc", seed=i, options={"runs": str(runs), "release": str(release) if i >= 2
                                                                 else None}) for i in range(4)]
    ended: dict = {}

    def campaign() -> None:
        try:
            ended["outcomes"] = run_campaign(specs, fake_episodes.held, progress=False, backend="ray",
                                             results=results)
        except BaseException as error:  # noqa: BLE001 - reported by the test
            ended["error"] = error

    with cluster_with_a_worker_node() as (cluster, worker):
        driver = threading.Thread(target=campaign, daemon=True)
        driver.start()
        try:
            _wait_for(lambda: len(_lines(results)) == 3 and sorted(_lines(runs)) == ["0", "1", "2", "3"],
                      "two finished and two running episodes")
            finished_before = [json.loads(line)["index"] for line in _lines(results)[1:]]
            cluster.remove_node(worker, allow_graceful=False)
            cluster.add_node(num_cpus=NODE_CPUS, node_ip_address=LOCAL_NODE_ADDRESS)
        finally:
            release.write_text("")
            driver.join(PATIENCE)
        assert not driver.is_alive(), "the lost episodes did not run again"
    assert "error" not in ended, ended
    outcomes = ended["outcomes"]
    assert sorted(finished_before) == [0, 1]
    assert sorted(_lines(runs)) == ["0", "1", "2", "2", "3", "3"]    # the finished ones were not run again
    assert [o["status"] for o in outcomes] == ["ok"] * 4, [o["error"] for o in outcomes]
    here = run_campaign(specs, fake_episodes.held, progress=False)
    untimed = [[{k: v for k, v in o.items() if k != "wall_time"} for o in each] for each in (outcomes, here)]
    assert untimed[0] == untimed[1]
