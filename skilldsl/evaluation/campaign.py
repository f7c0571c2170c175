"""Campaigns: many independent episodes, run serially, in parallel processes or on a Ray cluster, gathered in a
fixed order.

An *episode* is a pure function of its :class:`EpisodeSpec` (task, scene, encoder, seed, options): it builds
its own world, runs, scores and returns a JSON-able outcome dict. Every episode runs single-threaded
(:mod:`~skilldsl.evaluation.threads`), so its outcome does not depend on where it ran. :func:`run_campaign`
runs a list of specs

- in this process (``workers <= 1``), or in ``workers`` processes of a ``forkserver`` (else ``spawn``)
  :class:`~concurrent.futures.ProcessPoolExecutor` -- each PyBullet client is created inside the episode,
  i.e. inside its worker -- or, with ``backend="ray"``, as Ray tasks (:mod:`~skilldsl.evaluation.ray_backend`);
- and returns one outcome per spec **in the order of the specs**, whatever the order of completion, so a
  parallel campaign gives exactly the results of a serial one;
- with a tqdm progress bar on stderr (off when stderr is not a terminal or when ``progress=False``);
- isolating failures: an episode that raises is recorded as an outcome with ``status: "error"`` and the
  exception; a worker process that dies (a segfault in a native library) breaks the pool, after which the
  unfinished episodes are re-run one process each, so only the episode that kills its process is recorded
  as ``"worker crashed"`` (Ray re-runs an episode whose worker died once, likewise);
- resumably, given a results file (:mod:`~skilldsl.evaluation.episode_log`): each outcome is appended as it
  completes, and a campaign started again skips the episodes the file holds.

Every outcome carries ``index`` (position in the campaign), ``spec`` (the spec as a dict), ``status``
(``"ok"`` or ``"error"``), ``error`` (None or a message) and ``wall_time`` [s], plus whatever the episode
function returned.

>>> specs = [EpisodeSpec("demo", seed=s) for s in range(3)]
>>> [o["seed_squared"] for o in run_campaign(specs, square_seed_episode, progress=False)]
[0, 1, 4]
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import signal
import sys
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import asdict, dataclass, field
from typing import Any

from skilldsl.evaluation.splits import DEFAULT_SPLIT
from skilldsl.evaluation.worker import EpisodeFunction, crash_outcome, run_episode


@dataclass(frozen=True)
class EpisodeSpec:
    """What one episode is a function of.

    ``kind`` names the campaign (``"generalisation"``, ``"task"``, ...); ``task`` a task file path;
    ``scene`` a scene as a plain dict (:meth:`skilldsl.sim.scene.SceneSpec.to_dict`); ``encoder`` the
    motion encoder under test; ``seed`` the episode's seed; ``options`` anything else the episode reads
    (JSON-able values only).
    """

    kind: str
    task: str | None = None
    scene: dict | None = None
    encoder: str | None = None
    seed: int = 0
    options: dict = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> EpisodeSpec:
        return cls(**data)


def square_seed_episode(spec: dict[str, Any]) -> dict[str, Any]:
    """A trivial episode (the square of the seed), for the docstring example and smoke checks."""
    return {"seed_squared": spec["seed"] ** 2}


@contextlib.contextmanager
def _stdout_to_stderr():
    """Send whatever episodes print (PyBullet's C-level banner included) to stderr: stdout is the report's."""
    sys.stdout.flush()
    try:
        saved = os.dup(1)
    except OSError:   # no real stdout (embedded interpreters): nothing to protect
        yield
        return
    os.dup2(2, 1)
    try:
        yield
    finally:
        sys.stdout.flush()
        os.dup2(saved, 1)
        os.close(saved)


def _worker_init() -> None:
    """Worker processes write nothing to stdout (see :func:`_stdout_to_stderr`) and leave Ctrl-C to the
    campaign's process, which stops them."""
    os.dup2(2, 1)
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _context() -> multiprocessing.context.BaseContext:
    """forkserver where available (cheap, no inherited PyBullet state), else spawn; never plain fork."""
    method = "forkserver" if "forkserver" in multiprocessing.get_all_start_methods() else "spawn"
    return multiprocessing.get_context(method)


def _progress(total: int, enabled: bool | None, description: str):
    from tqdm import tqdm

    disable = (not sys.stderr.isatty()) if enabled is None else not enabled
    return tqdm(total=total, desc=description, unit="episode", file=sys.stderr, disable=disable,
                dynamic_ncols=True)


#: where :func:`run_campaign` runs episodes: this machine's processes, or a Ray cluster
BACKENDS = ("local", "ray")


def run_campaign(specs: Sequence[EpisodeSpec | dict[str, Any]], function: EpisodeFunction, workers: int = 1,
                 progress: bool | None = None, description: str = "episodes", backend: str = "local",
                 address: str | None = None, results: str | os.PathLike | None = None,
                 fresh: bool = False) -> list[dict[str, Any]]:
    """Run ``function`` on every spec; outcomes in spec order (see the module docstring).

    ``workers`` <= 1 runs in this process; more runs that many worker processes. ``backend`` ``"ray"`` runs
    the episodes as Ray tasks (:mod:`~skilldsl.evaluation.ray_backend`) on the cluster at ``address``, or
    on a local one of ``workers`` CPUs. ``results``: the campaign's results file
    (:mod:`~skilldsl.evaluation.episode_log`): episodes it already holds are not run again, the others are
    appended as they finish; ``fresh`` empties it first. ``progress`` None shows the bar only on a terminal.
    ``function`` must be importable by name (a module-level function) when ``workers > 1``.
    """
    from skilldsl.evaluation.episode_log import EpisodeLog

    if backend not in BACKENDS:
        raise ValueError(f"unknown backend {backend!r} (available: {', '.join(BACKENDS)})")
    dicts = [s.to_dict() if isinstance(s, EpisodeSpec) else dict(s) for s in specs]
    outcomes: list[dict[str, Any] | None] = [None] * len(dicts)
    name = f"{function.__module__}.{function.__qualname__}"
    with EpisodeLog(results, name, dicts, fresh) as log, _progress(len(dicts), progress, description) as bar, \
            _stdout_to_stderr():
        for index, outcome in log.finished().items():
            outcomes[index] = outcome
        bar.update(len(log.finished()))

        def finish(index: int, outcome: dict[str, Any]) -> None:
            outcomes[index] = log.append(outcome)
            bar.update(1)

        todo = [i for i, outcome in enumerate(outcomes) if outcome is None]
        if backend == "ray":
            from skilldsl.evaluation.ray_backend import run_on_ray

            run_on_ray(function, dicts, todo, finish, workers, address)
        elif workers <= 1:
            for index in todo:
                finish(index, run_episode(function, dicts[index], index))
        else:
            _run_parallel(function, dicts, todo, finish, workers)
    return [o for o in outcomes if o is not None]


def _run_parallel(function: EpisodeFunction, specs: list[dict], indices: list[int], finish, workers: int) -> None:
    finished: set[int] = set()

    def finish_once(index: int, outcome: dict[str, Any]) -> None:
        finished.add(index)
        finish(index, outcome)

    try:
        with _stopped_on_interrupt(ProcessPoolExecutor(max_workers=workers, mp_context=_context(),
                                                       initializer=_worker_init)) as pool:
            futures = {pool.submit(run_episode, function, specs[i], i): i for i in indices}
            _collect(futures, finish_once)
    except BrokenProcessPool:
        unfinished = [i for i in indices if i not in finished]
        _run_isolated(function, specs, unfinished, finish, workers)


@contextlib.contextmanager
def _stopped_on_interrupt(pool: ProcessPoolExecutor):
    """``pool``, shut down at the end; on Ctrl-C or SIGTERM (any exception) its workers are terminated at once
    instead of being left to finish the queue."""
    try:
        yield pool
    except BaseException:
        _terminate(pool)
        raise
    pool.shutdown(wait=True)


def _terminate(pool: ProcessPoolExecutor) -> None:
    pool.shutdown(wait=False, cancel_futures=True)
    for process in list((getattr(pool, "_processes", None) or {}).values()):
        process.terminate()   # no public way to stop a running worker before Python 3.14


def _collect(futures: dict[Future, int], finish) -> None:
    """Report results as they complete; a broken pool propagates (BrokenProcessPool)."""
    remaining = set(futures)
    while remaining:
        done, remaining = wait(remaining, return_when=FIRST_COMPLETED)
        broken = None
        for future in done:
            try:
                outcome = future.result()
            except BrokenProcessPool as error:
                broken = error
                continue
            finish(futures[future], outcome)
        if broken is not None:
            raise broken


def _run_isolated(function: EpisodeFunction, specs: list[dict], indices: list[int], finish, workers: int) -> None:
    """After a crash: each remaining episode in its own single-worker pool, ``workers`` at a time."""
    context = _context()
    queue = list(indices)
    running: dict[Future, tuple[int, ProcessPoolExecutor]] = {}
    try:
        while queue or running:
            while queue and len(running) < workers:
                index = queue.pop(0)
                pool = ProcessPoolExecutor(max_workers=1, mp_context=context, initializer=_worker_init)
                running[pool.submit(run_episode, function, specs[index], index)] = (index, pool)
            done, _ = wait(set(running), return_when=FIRST_COMPLETED)
            for future in done:
                index, pool = running.pop(future)
                try:
                    outcome = future.result()
                except BrokenProcessPool as error:
                    outcome = crash_outcome(specs[index], index, str(error) or "the process died")
                pool.shutdown(wait=True)
                finish(index, outcome)
    except BaseException:
        for _, pool in running.values():
            _terminate(pool)
        raise


@dataclass(frozen=True)
class Campaign:
    """A kind of campaign the ``skilldsl eval`` command can run.

    ``build(target, settings) -> list[EpisodeSpec]`` makes the episodes for a target (a task file or a
    skill folder) and the command's settings (``encoders``, ``trials``, ``scenes``, ``seed``, ...);
    ``episode(spec_dict) -> dict`` runs one (module level, picklable); ``summarise(outcomes) -> dict``
    aggregates (JSON-able); ``render(summary) -> str`` writes the markdown tables; ``plot(outcomes, summary,
    folder) -> list[paths]`` the figures; ``applies(target) -> bool`` says whether it fits a target.
    An ``exclusive`` campaign is made for one experiment (peg-in-ring, wiping): when one fits a target,
    ``--campaign all`` runs only the exclusive campaigns that fit, not the generic ones; they run the task with
    the encoders it declares unless ``--encoders`` says otherwise. A campaign that is not an evaluation on
    the cell (``in_all=False``, e.g. the reproduction tables) runs only when named; one that uses no scenes
    (``scenes=False``) has no scene split in its report. ``rates(summary) -> list[Rate]`` names the rates
    its report claims (:mod:`~skilldsl.evaluation.rates`): they go into the report's JSON with their
    intervals, and ``skilldsl eval --compare`` compares them cell by cell.
    """

    name: str
    description: str
    build: Callable[..., list[EpisodeSpec]]
    episode: EpisodeFunction
    summarise: Callable[[list[dict]], dict]
    render: Callable[[dict], str]
    plot: Callable[..., list] | None = None
    applies: Callable[[Any], bool] = lambda target: True
    exclusive: bool = False
    in_all: bool = True
    scenes: bool = True
    rates: Callable[[dict], list] = lambda summary: []


_CAMPAIGNS: dict[str, Campaign] = {}


def register_campaign(campaign: Campaign) -> Campaign:
    """Make ``campaign`` available to ``skilldsl eval --campaign NAME`` (later registrations replace)."""
    _CAMPAIGNS[campaign.name] = campaign
    return campaign


def task_named(prefix: str) -> Callable[[Any], bool]:
    """An ``applies`` test for a campaign made for one experiment: the target's task name starts with ``prefix``."""
    def applies(target) -> bool:
        try:
            return target.load().name.startswith(prefix)
        except Exception:  # noqa: BLE001 - a target that does not load does not fit; the CLI reports it
            return False

    return applies


def campaigns_for(target) -> list[Campaign]:
    """The campaigns ``--campaign all`` runs for ``target``: the exclusive ones that fit, else all that fit."""
    fitting = [c for c in campaigns().values() if c.in_all and c.applies(target)]
    exclusive = [c for c in fitting if c.exclusive]
    return exclusive or fitting


def campaigns() -> dict[str, Campaign]:
    """Every campaign by name: the plugins' (:mod:`skilldsl.plugins`, loaded on first use; skilldsl's own
    campaigns are plugins too), then those registered from Python."""
    from skilldsl.plugins import campaigns as plugin_campaigns

    return {campaign.name: campaign for campaign in plugin_campaigns()} | _CAMPAIGNS


@dataclass(frozen=True)
class Settings:
    """What ``skilldsl eval`` asks of a campaign: ``encoders`` under test, ``trials`` per skill and encoder
    (generalisation), ``scenes`` random scenes and ``disturbed`` random scenes with a scripted disturbance
    (task campaign), base ``seed``, robot-time ``max_time`` [s] per episode (None: the campaign's default),
    and the ``split`` of random scenes (:mod:`skilldsl.evaluation.splits`: ``dev`` to tune, ``test`` to
    report)."""

    encoders: tuple[str, ...]
    trials: int = 50
    scenes: int = 50
    seed: int = 0
    max_time: float | None = None
    disturbed: int = 20
    split: str = DEFAULT_SPLIT


@dataclass(frozen=True)
class Target:
    """What a campaign evaluates: a task file, optionally with skill ``skill`` read from ``skill_folder``
    (when ``skilldsl eval`` was given a skill folder, the reference task supplies goals and the tree)."""

    task: str
    skill: str | None = None
    skill_folder: str | None = None

    def load(self):
        """The task AST, with the skill folder swapped in."""
        from skilldsl.api import load_task
        from skilldsl.evaluation.episode import with_skill_folder

        task = load_task(self.task)
        if self.skill_folder is not None:
            task = with_skill_folder(task, self.skill, self.skill_folder)
        return task

    def to_options(self) -> dict[str, Any]:
        return {"skill_folder": self.skill_folder, "folder_skill": self.skill}

    @classmethod
    def from_spec(cls, spec: dict[str, Any]) -> Target:
        options = spec.get("options", {})
        return cls(spec["task"], options.get("folder_skill"), options.get("skill_folder"))
