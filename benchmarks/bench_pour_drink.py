"""Speed of the main job against real time: tasks/pour_drink.task on the PyBullet xArm6, camera included.

Each episode is the task run headless exactly as ``skilldsl run`` runs it (compiled tree, skills generated
by their encoders, goals from ArUco perception of rendered wrist-camera images); the models are trained
(or loaded) once before timing. Reports per episode the simulated time, wall time and process CPU time and
their ratios (goal: >= 10x faster than real time), and where the time goes (physics steps, motion
planning = safety check + IK, rendering, marker detection, trajectory generation).

    python benchmarks/bench_pour_drink.py [--scenario 1..4 (0: all)] [--task tasks/pour_drink.task]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from _timing import Timers  # benchmarks/ is on sys.path when a script runs

ROOT = Path(__file__).resolve().parents[1]


def episode(task_path: Path, scenario: int) -> dict:
    """One headless run of the task on study scenario ``scenario`` (1..4): timings and outcome."""
    import skilldsl.sim.robot as robot_module
    from skilldsl.api import compile as compile_task
    from skilldsl.api import load_task
    from skilldsl.runtime.loop import run
    from skilldsl.sim import PyBulletRobot
    from skilldsl.sim.safety import plan_motion
    from skilldsl.sim.scene import study_scenarios

    task = load_task(task_path)
    compiled = compile_task(task)
    for binding in {id(b): b for b in _bindings(compiled.root)}.values():
        binding.encoder()                                   # train or load outside the timed episode
    timers = Timers()
    wall0, cpu0 = time.perf_counter(), time.process_time()
    robot = PyBulletRobot(study_scenarios()[scenario - 1], seed=scenario)
    timers.wrap(robot.world, "step", "physics")
    timers.wrap(robot.camera, "_render_clean", "render")
    timers.wrap(robot_module, "plan_motion", "planning")
    for binding in _bindings(compiled.root):
        timers.wrap(binding.encoder(), "generate", "generate")
    try:
        timers.wrap(robot, "observe_markers", "observe")
        result = run(compiled.root, compiled.context(robot), metadata={"task": task.name})
        sim = robot.time
    finally:
        robot.close()
        robot_module.plan_motion = plan_motion
    wall, cpu = time.perf_counter() - wall0, time.process_time() - cpu0
    seconds = dict(timers.seconds)
    seconds["detect"] = seconds.get("observe", 0.0) - seconds.get("render", 0.0)
    return {"scenario": scenario, "status": result.status, "sim_s": sim, "wall_s": wall, "cpu_s": cpu,
            **{f"{k}_s": v for k, v in seconds.items()}}


def _bindings(root):
    from skilldsl.nodes import SkillAction

    return [node.binding for node in root.iterate() if isinstance(node, SkillAction)]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", type=int, default=0, help="1..4; 0 runs all four")
    parser.add_argument("--task", default=str(ROOT / "tasks" / "pour_drink.task"))
    args = parser.parse_args()
    scenarios = [args.scenario] if args.scenario else [1, 2, 3, 4]
    from skilldsl.evaluation.threads import one_thread

    with one_thread():      # as every campaign episode runs (BLAS, OpenCV and torch at one thread each)
        rows = [episode(Path(args.task), s) for s in scenarios]
    keys = ["scenario", "status", "sim_s", "wall_s", "cpu_s", "physics_s", "planning_s", "render_s", "detect_s",
            "generate_s"]
    print("| " + " | ".join(keys) + " | x real time (wall) | x real time (cpu) |")
    print("|" + "---|" * (len(keys) + 2))
    for row in rows:
        cells = [f"{row.get(k, 0.0):.2f}" if isinstance(row.get(k, 0.0), float) else str(row.get(k)) for k in keys]
        print("| " + " | ".join(cells) + f" | {row['sim_s'] / row['wall_s']:.1f} | {row['sim_s'] / row['cpu_s']:.1f} |")
    total_sim, total_wall = sum(r["sim_s"] for r in rows), sum(r["wall_s"] for r in rows)
    total_cpu = sum(r["cpu_s"] for r in rows)
    print(f"\nall: {total_sim:.1f} s simulated in {total_wall:.1f} s wall ({total_sim / total_wall:.1f}x real time), "
          f"{total_sim / total_cpu:.1f}x per CPU second")


if __name__ == "__main__":
    main()
