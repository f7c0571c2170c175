"""The Ray backend on a local cluster (loopback, two CPUs): the same outcomes as the local backend, episode by
episode; a worker killed mid-episode; files reaching the workers through the object store."""

from __future__ import annotations

import hashlib
import json

import fake_episodes
import pytest
from test_episode import PROBE, REACH

from skilldsl.cli import main
from skilldsl.evaluation import EpisodeSpec, run_campaign
from skilldsl.evaluation.ray_backend import local_cluster

TIMING = ("wall_time", "episode_wall_time", "wall_time_mean")


@pytest.fixture(scope="module")
def cluster():
    with local_cluster(2):
        yield


def _untimed(value):
    if isinstance(value, dict):
        return {k: _untimed(v) for k, v in value.items() if k not in TIMING}
    if isinstance(value, list):
        return [_untimed(v) for v in value]
    return value


def test_a_ray_campaign_equals_the_local_one_episode_by_episode(cluster, tmp_path, capsys):
    probe = tmp_path / "probe.task"
    probe.write_text(PROBE.format(reach=REACH))
    reports = {}
    for backend in ("local", "ray"):
        out = tmp_path / backend
        code = main(["eval", str(probe), "--encoders", "dmp", "--trials", "2", "--out", str(out), "--json",
                     "--no-progress", "--backend", backend, "--workers", "1" if backend == "local" else "2"])
        captured = capsys.readouterr()
        assert code == 0, captured.err
        reports[backend] = json.loads(captured.out), json.loads((out / "generalisation.outcomes.json").read_text())
    (local_summary, local), (ray_summary, ray) = reports["local"], reports["ray"]
    assert [o["status"] for o in ray["outcomes"]] == ["ok", "ok"]
    assert _untimed(ray["outcomes"]) == _untimed(local["outcomes"])
    assert _untimed(ray_summary) == _untimed(local_summary)
    assert ray["outcomes"][0]["runs"][0]["trajectory"]            # a real episode, not an empty one


def test_a_worker_killed_mid_episode_runs_again_once_then_is_an_error(cluster, tmp_path):
    kills = {1: "once", 2: "always"}
    specs = [EpisodeSpec("fake", encoder="enc", seed=i,
                         options={"kill": kills.get(i), "marker": str(tmp_path / f"killed{i}")}) for i in range(4)]
    outcomes = run_campaign(specs, fake_episodes.killed, progress=False, backend="ray")
    assert [o["index"] for o in outcomes] == [0, 1, 2, 3]
    assert [o["status"] for o in outcomes] == ["ok", "ok", "error", "ok"]
    assert outcomes[2]["error"].startswith("worker crashed: ")
    assert outcomes[1]["value"] == fake_episodes.noisy(specs[1].to_dict())["value"]   # re-run, completed


def test_the_task_file_reaches_the_workers_as_a_copy(cluster, tmp_path):
    task = tmp_path / "probe.task"
    task.write_text(PROBE.format(reach=REACH))
    digest = hashlib.sha256(str(task.resolve()).encode()).hexdigest()
    spec = EpisodeSpec("fake", task=str(task), options={"given_path_sha": digest})
    [on_ray] = run_campaign([spec], fake_episodes.reads_task, progress=False, backend="ray")
    [here] = run_campaign([spec], fake_episodes.reads_task, progress=False)
    assert on_ray["text"] == here["text"] == task.read_text()
    assert here["read_at_given_path"] and not on_ray["read_at_given_path"]
    assert on_ray["spec"] == here["spec"]


def test_a_node_whose_skilldsl_differs_from_the_drivers_runs_no_episode(cluster, monkeypatch):
    from skilldsl.evaluation import ray_backend

    assert len(ray_backend.skilldsl_digest()) == 64
    monkeypatch.setattr(ray_backend, "skilldsl_digest", lambda: "another version")   # the driver's, only
    [outcome] = run_campaign([EpisodeSpec("fake", encoder="enc")], fake_episodes.noisy, progress=False,
                             backend="ray")
    assert outcome["status"] == "error" and "value" not in outcome
    assert outcome["error"].startswith("not run: RuntimeError: the skilldsl installed on this node")
