"""Soak: many real episodes in one worker process, which must stay flat.

Runs ``--episodes`` trials (default 1,000) of the generalisation campaign's PICK episode of
tasks/pour_drink.task (``skilldsl eval``'s own episode function, through the worker's ``run_episode``) one after
the other in this process, as one worker of a campaign runs them: each builds its PyBullet cell for a new random
scene (the arm, its IK copy, the camera, the tags' textures), moves to a random start, picks with goals from
ArUco perception of rendered images, lifts, scores and closes the cell. It prints, after episodes 1, 10, 50 and
then every ``--every``, the resident memory, the open file descriptors, the PyBullet clients still connected, the
last episode's world (bodies, constraints, textures) and a fresh client's (what would outlive its client), and
Python's live objects; then fails (exit 1) if the resident memory after the last episode exceeds that after
episode ``--baseline`` (default 50) by more than 10%, if the file descriptors, connected clients or a fresh
client's counts grew, or if any episode after the baseline left more bodies, constraints or textures in its world
than every episode up to it.

    nice -n 10 python benchmarks/bench_soak.py [--episodes 1000] [--every 50] [--baseline 50]
"""

from __future__ import annotations

import argparse
import gc
import os
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TASK = ROOT / "tasks" / "pour_drink.task"
#: allowed growth of the resident memory from the baseline episode to the last
MAX_GROWTH = 0.10


def resident_mb() -> float:
    """This process's resident memory now [MB] (not the peak: what it holds)."""
    pages = int(Path("/proc/self/statm").read_text().split()[1])
    return pages * os.sysconf("SC_PAGE_SIZE") / 2**20


def open_files() -> int:
    return len(os.listdir("/proc/self/fd"))


def pick_specs(episodes: int) -> list[dict]:
    """``episodes`` trials of the generalisation campaign's PICK episode, with the encoder the task declares."""
    from skilldsl.api import load_task
    from skilldsl.evaluation import generalisation
    from skilldsl.evaluation.campaign import Settings, Target

    target = Target(str(TASK), "pick", None)
    encoder = load_task(TASK).skill("pick").encoder
    specs = generalisation.build(target, Settings((encoder,), trials=episodes))
    return [spec.to_dict() for spec in specs]


class WorldWatch:
    """The census of each episode's world, taken as the episode closes its robot: the last one, and the most of
    each count so far (an episode's world holds one constraint more when its grasp welded the cup: compared
    window to window, a count that grows shows and one that varies with the outcome does not)."""

    def __init__(self) -> None:
        from skilldsl.sim.robot import PyBulletRobot

        self.last = None
        self.most = {"bodies": 0, "constraints": 0, "textures": 0}
        close = PyBulletRobot.close

        def close_counted(robot) -> None:
            from skilldsl.sim.census import census

            if robot.world.client >= 0:
                self.last = census(robot.world.client)
                self.most = {key: max(value, getattr(self.last, key)) for key, value in self.most.items()}
            close(robot)

        PyBulletRobot.close = close_counted


def sample(episode: int, watch: WorldWatch, successes: int, wall: float) -> dict:
    from skilldsl.sim.census import connected_clients, fresh_client_census

    gc.collect()
    world, fresh = watch.last, fresh_client_census()
    return {"episode": episode, "rss_mb": resident_mb(), "fds": open_files(), "clients": len(connected_clients()),
            "bodies": world.bodies, "constraints": world.constraints, "textures": world.textures,
            "most": dict(watch.most),
            "fresh": (fresh.bodies, fresh.constraints, fresh.textures), "objects": len(gc.get_objects()),
            "successes": successes, "wall_s": wall}


def print_row(row: dict) -> None:
    print(f"{row['episode']:>8} {row['rss_mb']:>8.1f} {row['fds']:>4} {row['clients']:>7} {row['bodies']:>6} "
          f"{row['constraints']:>11} {row['textures']:>8} {str(row['fresh']):>11} {row['objects']:>9} "
          f"{row['successes'] / row['episode']:>6.1%} {row['wall_s'] / row['episode']:>6.2f}", flush=True)


def verdict(baseline: dict, last: dict, later_most: dict) -> list[str]:
    """What grew from ``baseline`` to ``last`` beyond the bounds (empty: flat); the worlds' counts compared as
    the most of any episode up to the baseline against the most of any after it (``later_most``)."""
    problems = []
    growth = last["rss_mb"] / baseline["rss_mb"] - 1
    if growth > MAX_GROWTH:
        problems.append(f"resident memory grew {growth:+.1%} (more than {MAX_GROWTH:.0%})")
    for key in ("fds", "clients", "fresh"):
        if last[key] > baseline[key]:
            problems.append(f"{key} grew from {baseline[key]} to {last[key]}")
    for key, most in later_most.items():
        if most > baseline["most"][key]:
            problems.append(f"the episodes' worlds held up to {most} {key} after episode {baseline['episode']}, "
                            f"at most {baseline['most'][key]} before")
    return problems


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=1000)
    parser.add_argument("--every", type=int, default=50, help="print a row every N episodes (default 50)")
    parser.add_argument("--baseline", type=int, default=50, help="the episode growth is measured from (default 50)")
    args = parser.parse_args(argv)
    if not 1 <= args.baseline <= args.episodes:
        parser.error("--baseline must be between 1 and --episodes")

    from skilldsl.api import load_task
    from skilldsl.evaluation import generalisation
    from skilldsl.evaluation.episode import prepare_models
    from skilldsl.evaluation.worker import run_episode

    prepare_models(load_task(TASK), (), progress=False)   # train or load once, outside the soak
    specs = pick_specs(args.episodes)
    watch = WorldWatch()
    marks = sorted({1, 10, args.baseline, args.episodes, *range(args.every, args.episodes + 1, args.every)})
    print(f"soak: {len(specs)} PICK episodes of the generalisation campaign ({TASK.name}) in process "
          f"{os.getpid()}, Python {sys.version.split()[0]}")
    print(f"{'episode':>8} {'rss MB':>8} {'fds':>4} {'clients':>7} {'bodies':>6} {'constraints':>11} "
          f"{'textures':>8} {'fresh':>11} {'objects':>9} {'ok':>6} {'s/ep':>6}")
    rows, successes, errors, started = {}, 0, 0, time.perf_counter()
    for index, spec in enumerate(specs):
        outcome = run_episode(generalisation.episode, spec, index)
        errors += outcome["status"] != "ok"
        successes += bool(outcome.get("success"))
        if index + 1 in marks:
            rows[index + 1] = sample(index + 1, watch, successes, time.perf_counter() - started)
            print_row(rows[index + 1])
        if index + 1 == args.baseline:
            watch.most = dict.fromkeys(watch.most, 0)   # from here on: the most of the episodes after the baseline
    problems = verdict(rows[args.baseline], rows[args.episodes], watch.most)
    print(f"episodes with an error: {errors}")
    print(f"resident memory: {rows[args.baseline]['rss_mb']:.1f} MB after episode {args.baseline}, "
          f"{rows[args.episodes]['rss_mb']:.1f} MB after episode {args.episodes} "
          f"({rows[args.episodes]['rss_mb'] / rows[args.baseline]['rss_mb'] - 1:+.1%}; bound {MAX_GROWTH:+.0%})")
    for problem in problems:
        print(f"FAIL: {problem}")
    print("flat" if not problems and not errors else "NOT FLAT" if problems else "flat, but episodes failed")
    return 1 if problems or errors else 0


if __name__ == "__main__":
    sys.exit(main())
