"""The Ray backend of :func:`~skilldsl.evaluation.run_campaign`: every episode a Ray task on a cluster.

- *Cluster*: the one at ``address`` (``ray start --head`` on one machine, ``ray start --address HEAD:PORT``
  on the others), or, without an address, a local one of ``workers`` CPUs on the loopback address, stopped
  at the end. A session already open in this process (``ray.init`` by the caller) is used as it is.
- *Files*: the task files, skill folders with their trained models and data sets that the specs name travel
  as one zip through Ray's object store (:mod:`~skilldsl.evaluation.bundle`); no shared file system is
  needed. The episode function travels by reference when it is skilldsl's (every node has skilldsl
  installed), by value otherwise (a campaign defined in a script or a test; the modules it imports must be
  installed on the nodes: an episode a worker cannot load is an error outcome ``"not run: <why>"``). A node
  whose skilldsl differs from the driver's (:func:`skilldsl_digest`) runs no episode: each is ``"not run"``.
- *Faults*: an exception inside an episode is an error outcome already (:func:`run_episode`), never
  retried. A worker that dies (killed, out of memory, its node gone) has its episode run once more,
  wherever Ray places it; a second death is an error outcome ``"worker crashed: <Ray's reason>"``. The
  campaign goes on either way, and the finished outcomes are the driver's, so a node that leaves loses none.
- *Interrupts*: Ctrl-C or SIGTERM in the driver cancels every unfinished task.

Each task asks for one CPU; episodes are single-threaded (:mod:`~skilldsl.evaluation.threads`), so the
outcomes are those of the local backend, episode by episode.
"""

from __future__ import annotations

import contextlib
import dataclasses
import functools
import hashlib
import logging
import os
import re
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import skilldsl
from skilldsl.errors import UserError

#: how often a task whose worker died is run again before its episode is reported as crashed
RETRIES_AFTER_A_CRASH = 1
#: the address of a local cluster: loopback only, nothing is exposed to the network
LOCAL_NODE_ADDRESS = "127.0.0.1"
#: the environment of a local cluster's processes: Ray advertises a node given 127.0.0.1 under the machine's
#: network address unless "clusters" are off (the setting meant for macOS and Windows, where Ray runs on one
#: machine only), and reports usage statistics over the network unless told not to
LOCAL_CLUSTER_ENV = {"RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER": "0", "RAY_USAGE_STATS_ENABLED": "0"}

#: the driver's session: no dashboard, the workers' output left in their log files (stdout is the report's)
SESSION_OPTIONS = {"include_dashboard": False, "log_to_driver": False, "logging_level": logging.WARNING}

INSTALL_HINT = "the Ray backend needs Ray: pip install 'skilldsl[ray]'"


def run_on_ray(function: Callable[[dict], dict], specs: list[dict[str, Any]], indices: list[int],
               finish: Callable[[int, dict], None], workers: int = 1, address: str | None = None) -> None:
    """Run episodes ``indices`` of ``specs`` as Ray tasks, calling ``finish(index, outcome)`` as each ends."""
    if not indices:
        return
    ray = _import_ray()
    from skilldsl.evaluation.bundle import FileBundle

    bundle = FileBundle.of_specs([specs[i] for i in indices])
    with _session(ray, workers, address):
        _ship_by_value_unless_installed(ray, function)
        task = ray.remote(num_cpus=1, max_retries=RETRIES_AFTER_A_CRASH, retry_exceptions=False)(_remote_episode)
        files, manifest = ray.put(bundle.data), ray.put(dataclasses.replace(bundle, data=b""))
        code = skilldsl_digest()
        pending = {task.remote(function, specs[i], i, files, manifest, code): i for i in indices}
        try:
            _collect(ray, pending, specs, finish)
        except BaseException:
            for ref in pending:
                ray.cancel(ref, force=True)
            raise


def _remote_episode(function, spec: dict, index: int, data: bytes, bundle, code: str) -> dict:
    """Inside a Ray worker: unpack the files (once per node), run the episode on the localised spec, and
    return the outcome with the driver's paths and spec."""
    from skilldsl.evaluation.bundle import unpack
    from skilldsl.evaluation.worker import run_episode

    if skilldsl_digest() != code:
        raise RuntimeError(f"the skilldsl installed on this node ({Path(skilldsl.__file__).parent}) is not the "
                           "driver's: install the same version on every node")
    if not bundle.digest:
        return run_episode(function, spec, index)
    folder = unpack(data, bundle.digest)
    outcome = bundle.restore(run_episode(function, bundle.localise(spec, folder), index), folder)
    outcome["spec"] = spec
    return outcome


def _collect(ray, pending: dict, specs: list[dict], finish) -> None:
    from skilldsl.evaluation.worker import crash_outcome

    while pending:
        done, _ = ray.wait(list(pending), num_returns=1)
        for ref in done:
            index = pending.pop(ref)
            try:
                outcome = ray.get(ref)
            except ray.exceptions.RayTaskError as error:      # the worker could not run it (an import failed)
                outcome = {**crash_outcome(specs[index], index, ""), "error": f"not run: {_last_line(error)}"}
            except ray.exceptions.RayError as error:          # the worker died, twice
                outcome = crash_outcome(specs[index], index, _first_line(error))
            finish(index, outcome)


@functools.cache
def skilldsl_digest() -> str:
    """SHA-256 of skilldsl's own files (code, grammar, schemas) as installed in this process: the same on the
    driver and a worker, or the worker would not run the episodes as the driver's machine does."""
    package = Path(skilldsl.__file__).parent
    digest = hashlib.sha256()
    for path in sorted(p for p in package.rglob("*") if p.suffix in (".py", ".lark", ".json") and p.is_file()):
        digest.update(path.relative_to(package).as_posix().encode() + b"\0" + path.read_bytes() + b"\0")
    return digest.hexdigest()


def _lines(error: Exception) -> list[str]:
    text = re.sub(r"\x1b\[[0-9;]*m", "", str(error))         # Ray colours its messages
    return [line.strip() for line in text.splitlines() if line.strip()] or [type(error).__name__]


def _first_line(error: Exception) -> str:
    """Ray's reason for a dead worker: its class and the first line of its message."""
    return f"{type(error).__name__}: {_lines(error)[0]}"


def _last_line(error: Exception) -> str:
    """The exception at the bottom of a task's error (after Ray's traceback)."""
    return _lines(error)[-1]


@contextlib.contextmanager
def _session(ray, workers: int, address: str | None):
    """Connected to the cluster for the body: the caller's session, the one at ``address``, or a local one."""
    if ray.is_initialized():
        yield
    elif not address:
        with local_cluster(workers):
            yield
    else:
        try:
            ray.init(address=address, **SESSION_OPTIONS)
        except ConnectionError as error:
            raise UserError(f"cannot connect to the Ray cluster at {address}: {error}") from None
        try:
            yield
        finally:
            ray.shutdown()


@contextlib.contextmanager
def local_cluster(cpus: int):
    """A Ray cluster of ``cpus`` CPUs on this machine, reachable on the loopback address only, for the body."""
    ray = _import_ray()
    with _loopback_only(ray):
        ray.init(address="local", num_cpus=max(1, cpus), _node_ip_address=LOCAL_NODE_ADDRESS, **SESSION_OPTIONS)
        try:
            yield
        finally:
            ray.shutdown()


@contextlib.contextmanager
def _loopback_only(ray):
    """A local cluster kept on the loopback address (see :data:`LOCAL_CLUSTER_ENV`) while it runs."""
    constants = ray._private.ray_constants
    saved_env = {name: os.environ.get(name) for name in LOCAL_CLUSTER_ENV}
    saved_constant = constants.ENABLE_RAY_CLUSTER
    os.environ.update(LOCAL_CLUSTER_ENV)
    constants.ENABLE_RAY_CLUSTER = False       # read by this process before it starts Ray's processes
    try:
        yield
    finally:
        constants.ENABLE_RAY_CLUSTER = saved_constant
        for name, value in saved_env.items():
            if value is None:
                os.environ.pop(name, None)
            else:
                os.environ[name] = value


def _ship_by_value_unless_installed(ray, function) -> None:
    """Episode functions outside skilldsl (a script's, a test's) may not be importable on the nodes: send
    their module's code along with the tasks."""
    module = sys.modules.get(function.__module__)
    if module is not None and function.__module__ != "__main__" and not function.__module__.startswith("skilldsl."):
        ray.cloudpickle.register_pickle_by_value(module)


def _import_ray():
    try:
        import ray
    except ImportError:
        raise UserError(INSTALL_HINT) from None
    return ray
