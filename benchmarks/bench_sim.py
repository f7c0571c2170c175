"""Speed of the simulated cell against real time: one scripted POUR_DRINK episode, camera included.

The episode uses only the Robot interface and perception (as a task would): look at the table and detect
the tags, PICK the container (approach, descend, close, lift), PLACE_TO_ALIGN it over the receiving box,
POUR (tilt, wait, tilt back). Goals come from the perceived tags, never from ground truth; ground truth is
read once at the end to say whether the particles ended up in the box.

Reports simulated time, wall time and process CPU time, their ratio (goal: >= 10x faster than real time),
and where the time goes (physics steps, motion planning = safety check + IK, rendering, detection).

    python benchmarks/bench_sim.py [--scenario 1..4] [--particles 24] [--repeat 1]
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from _timing import Timers  # benchmarks/ is on sys.path when a script runs

import skilldsl.sim.robot as robot_module
from skilldsl.demos import Trajectory
from skilldsl.geometry import Pose
from skilldsl.robot import MotionStatus
from skilldsl.sim import scoring
from skilldsl.sim.robot import PyBulletRobot, RobotConfig
from skilldsl.sim.safety import plan_motion
from skilldsl.sim.scene import BOX_MARKER, CONTAINER_MARKER, LOOK_POSE, object_from_tag, study_scenarios

DOWN = np.array([1.0, 0.0, 0.0, 0.0])
GRASP_HEIGHT = 0.055      # TCP above the container's bottom [m]
CARRY_HEIGHT = 0.22


def min_jerk_line(start: Pose, goal: Pose, duration: float, gripper: float, dt: float = 0.02) -> Trajectory:
    t = np.arange(0.0, duration + dt / 2, dt)
    s = t / duration
    s = 10 * s**3 - 15 * s**4 + 6 * s**5
    position = start.position + s[:, None] * (goal.position - start.position)
    delta = (start.rotation.inv() * goal.rotation).as_rotvec()
    from scipy.spatial.transform import Rotation

    quaternion = (start.rotation * Rotation.from_rotvec(s[:, None] * delta)).as_quat()
    return Trajectory(t, position, quaternion, np.full(t.shape, gripper))


def move(robot: PyBulletRobot, goal: Pose, duration: float, gripper: float) -> None:
    robot.execute(min_jerk_line(robot.tcp_pose(), goal, duration, gripper))
    while robot.motion().status is MotionStatus.RUNNING:
        robot.advance(robot.control_period)
    if robot.motion().status is not MotionStatus.SUCCEEDED:
        raise RuntimeError(f"motion failed: {robot.motion().message}")


def episode(scenario: int, particles: int, config: RobotConfig | None = None) -> dict:
    """Run the scripted POUR_DRINK on one of the study's scenarios; returns the timings and outcome."""
    spec = study_scenarios(particles)[scenario - 1]
    timers = Timers()
    wall0, cpu0 = time.perf_counter(), time.process_time()
    robot = PyBulletRobot(spec, seed=scenario, config=config)
    setup = time.perf_counter() - wall0
    timers.wrap(robot.world, "step", "physics")
    timers.wrap(robot.camera, "_render_clean", "render")
    timers.wrap(robot_module, "plan_motion", "planning")
    try:
        # look at the whole table: the image's long side along the table's width (base y)
        move(robot, LOOK_POSE, 2.0, 1.0)
        start = time.perf_counter()
        seen = robot.observe_markers()
        detect = time.perf_counter() - start
        if not {CONTAINER_MARKER, BOX_MARKER} <= set(seen):
            raise RuntimeError(f"tags not visible from the look pose: saw {sorted(seen)}")
        scene = robot.scene
        cup = object_from_tag(seen[CONTAINER_MARKER].pose, scene.tag_in_object[CONTAINER_MARKER])
        box = object_from_tag(seen[BOX_MARKER].pose, scene.tag_in_object[BOX_MARKER])
        # PICK: above the container, down, close, lift
        cx, cy = cup.position[:2]
        move(robot, Pose([cx, cy, CARRY_HEIGHT], DOWN), 3.0, 1.0)
        move(robot, Pose([cx, cy, GRASP_HEIGHT], DOWN), 2.0, 1.0)
        robot.set_gripper(0.0)
        while robot.motion().status is MotionStatus.RUNNING:
            robot.advance(robot.control_period)
        move(robot, Pose([cx, cy, CARRY_HEIGHT], DOWN), 2.0, 0.0)
        picked = scoring.lifted_between_fingers(robot, "container")
        # PLACE_TO_ALIGN: the container 5 cm beside the box centre, on the container's side along the table's
        # width, so that tilting it sideways (the xArm's comfortable pouring direction) puts the rim above it
        side = 1.0 if cup.position[1] >= box.position[1] else -1.0
        align_xy = box.position[:2] + np.array([0.0, 0.05 * side])
        move(robot, Pose([*align_xy, CARRY_HEIGHT], DOWN), 4.0, 0.0)
        # POUR: tilt about the base x axis so that the rim swings towards the box centre
        aligned = robot.tcp_pose()
        move(robot, aligned.rotated([1.0, 0.0, 0.0], np.radians(115) * side, frame="world"), 3.0, 0.0)
        robot.advance(1.5)
        move(robot, aligned, 3.0, 0.0)
        poured = scoring.fraction_in_box(robot, "drop_box")
        sim_time = robot.time
    finally:
        robot.close()
        robot_module.plan_motion = plan_motion
    wall, cpu = time.perf_counter() - wall0, time.process_time() - cpu0
    return {"scenario": scenario, "sim_s": sim_time, "wall_s": wall, "cpu_s": cpu, "setup_s": setup,
            "observe_s": detect, "picked": picked, "in_box": poured, **{f"{k}_s": v for k, v in timers.seconds.items()}}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", type=int, default=0, help="1..4; 0 runs all four")
    parser.add_argument("--particles", type=int, default=24)
    parser.add_argument("--time-step", type=float, default=None, help="physics step [s] (default: RobotConfig's)")
    parser.add_argument("--solver-iterations", type=int, default=None)
    args = parser.parse_args()
    overrides = {k: v for k, v in (("time_step", args.time_step), ("solver_iterations", args.solver_iterations))
                 if v is not None}
    config = RobotConfig(**overrides)
    print(f"physics step {config.time_step} s, {config.solver_iterations} solver iterations, control period "
          f"{config.control_period} s, camera {config.camera_width}x{config.camera_height}, "
          f"{config.observation_frames} frames per observation\n")
    scenarios = [args.scenario] if args.scenario else [1, 2, 3, 4]
    rows = [episode(s, args.particles, config) for s in scenarios]
    keys = ["scenario", "sim_s", "wall_s", "cpu_s", "setup_s", "physics_s", "planning_s", "render_s", "observe_s",
            "picked", "in_box"]
    print("| " + " | ".join(keys) + " | x real time (wall) | x real time (cpu) |")
    print("|" + "---|" * (len(keys) + 2))
    for row in rows:
        cells = [f"{row.get(k, 0):.2f}" if isinstance(row.get(k, 0), float) else str(row.get(k)) for k in keys]
        print("| " + " | ".join(cells) + f" | {row['sim_s'] / row['wall_s']:.1f} | {row['sim_s'] / row['cpu_s']:.1f} |")
    total_sim = sum(r["sim_s"] for r in rows)
    print(f"\nall: {total_sim:.1f} s simulated in {sum(r['wall_s'] for r in rows):.1f} s wall "
          f"({total_sim / sum(r['wall_s'] for r in rows):.1f}x real time), "
          f"{total_sim / sum(r['cpu_s'] for r in rows):.1f}x per CPU second")


if __name__ == "__main__":
    main()
