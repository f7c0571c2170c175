"""Tag poses the cell's robot perceives at the observation pose, per wrist-camera resolution, against ground
truth: what the POUR_DRINK episodes' goals are made of.

For each scene (the four study scenarios and random scenes), a :class:`~skilldsl.sim.PyBulletRobot` at its
home pose observes the table as the tasks' ``look`` does (``observe_markers``: one render, two noisy frames,
ArUco + depth), once per resolution. Printed per resolution: the tags found out of the scene's tags, the
mean and maximum position and angle error of the perceived poses against the simulator's (scoring only),
and the CPU time of an observation::

    python benchmarks/bench_cell_perception.py [--sizes 640x480 320x240] [--random 12]
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np


def observe(scene, seed: int, width: int, height: int) -> tuple[int, int, list[tuple[float, float]], float]:
    """(object tags found, object tags in the scene, [(position error [mm], angle error [deg])], observation
    CPU [s]). Object tags are the container's and the box's, which the POUR_DRINK goals come from (the four
    table-spot tags at the table's corners are mostly outside the image from the home pose)."""
    from skilldsl.sim import PyBulletRobot
    from skilldsl.sim.markers import marker_pose_ground_truth
    from skilldsl.sim.robot import RobotConfig

    with PyBulletRobot(scene, seed=seed, config=RobotConfig(camera_width=width, camera_height=height)) as robot:
        start = time.process_time()
        seen = robot.observe_markers()
        cpu = time.process_time() - start
        errors = []
        tags = [o.marker_id for o in robot.scene.spec.objects if o.marker_id is not None]
        for marker_id in tags:
            handle = robot.scene.markers[marker_id]
            if marker_id in seen:
                truth = marker_pose_ground_truth(robot.world.client, handle)
                distance, angle = seen[marker_id].pose.distance_to(truth)
                errors.append((distance * 1000.0, angle))
        return len(errors), len(tags), errors, cpu


def main() -> None:
    from skilldsl.sim.scene import random_scene, study_scenarios

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", nargs="+", default=["640x480", "480x360", "320x240"])
    parser.add_argument("--random", type=int, default=12, help="random scenes 0..N-1 besides the study's four")
    args = parser.parse_args()
    scenes = [(f"scenario {i + 1}", spec, i + 1) for i, spec in enumerate(study_scenarios())]
    scenes += [(f"random {k}", random_scene(k), k) for k in range(args.random)]
    print("| size | object tags found | mean / max position error [mm] | mean / max angle error [deg] | "
          "observation CPU [s] |\n|---|---|---|---|---|")
    for size in args.sizes:
        width, height = (int(v) for v in size.split("x"))
        found = total = 0
        errors, cpus, missed = [], [], []
        for name, spec, seed in scenes:
            n, m, e, cpu = observe(spec, seed, width, height)
            found, total = found + n, total + m
            errors += e
            cpus.append(cpu)
            if n < m:
                missed.append(name)
        position, angle = np.array(errors).T
        print(f"| {size} | {found} / {total} | {position.mean():.3f} / {position.max():.3f} | "
              f"{angle.mean():.3f} / {angle.max():.3f} | {statistics.median(cpus):.3f} |", flush=True)
        if missed:
            print(f"  missed a tag in: {', '.join(missed)}")


if __name__ == "__main__":
    main()
