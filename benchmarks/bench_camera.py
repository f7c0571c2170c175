"""Wrist-camera cost and accuracy per image size: TinyRenderer RGB-D render + ArUco detection and pose.

The scene is a cell like the real one: floor, table, the xArm6 with gripper from pybullet_data (its meshes
dominate the rendering cost when in view), a box with a 30 mm tag on top and one on a side, and a table tag.
For each resolution the camera looks at the top tag from 16 viewpoints (0.3-0.5 m, 0-40 deg off the tag
normal) and we print the median render time, detection time, and the mean / max position and angle error
against ground truth; then the same with pixel and depth noise over 3 averaged frames. Times are CPU times
of this process (TinyRenderer and the detector are single-threaded), so other load on a shared machine does
not inflate them. Run::

    python benchmarks/bench_camera.py [--sizes 640x480 424x240 320x240] [--repeats 3]
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np
import pybullet as p
import pybullet_data
from scipy.spatial.transform import Rotation

from skilldsl.geometry import Pose
from skilldsl.perception import MarkerDetector
from skilldsl.sim.camera import WristCamera
from skilldsl.sim.markers import add_fixed_marker, attach_marker, marker_pose_ground_truth

LOOK_DOWN = Rotation.from_euler("x", 180, degrees=True)
VIEWS = [(d, tilt, az) for d in (0.3, 0.4, 0.5) for tilt in (0.0, 20.0) for az in (0.0, 140.0)] + [
    (0.35, 40.0, 60.0), (0.45, 40.0, 250.0), (0.5, 30.0, 300.0), (0.3, 35.0, 180.0)]


def build_cell(client: int):
    """Floor, table, xArm6 with gripper, a box with two tags, a table tag; returns the tags."""
    p.setAdditionalSearchPath(pybullet_data.getDataPath(), physicsClientId=client)
    p.loadURDF("plane.urdf", physicsClientId=client)
    table = p.createVisualShape(p.GEOM_BOX, halfExtents=[0.5, 0.5, 0.01], rgbaColor=[0.55, 0.55, 0.55, 1],
                                physicsClientId=client)
    p.createMultiBody(0, -1, table, basePosition=[0.4, 0, 0.01], physicsClientId=client)
    p.loadURDF("xarm/xarm6_with_gripper.urdf", [0, 0, 0.02], useFixedBase=True, physicsClientId=client)
    half = [0.04, 0.04, 0.03]
    box = p.createMultiBody(0.3, p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=client),
                            p.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=[0.6, 0.45, 0.3, 1],
                                                physicsClientId=client),
                            basePosition=[0.4, 0.0, 0.05],
                            baseOrientation=Rotation.from_euler("z", 25, degrees=True).as_quat(),
                            physicsClientId=client)
    top = attach_marker(client, box, 7, 0.03, Pose([0, 0, 0.03]))
    side = attach_marker(client, box, 11, 0.03, Pose([0.04, 0, 0], Rotation.from_matrix(
        np.column_stack([[0, 1, 0], [0, 0, 1], [1, 0, 0]])).as_quat()))
    add_fixed_marker(client, 3, 0.03, Pose([0.4, 0.15, 0.02]))
    return top, side


def view_pose(target: np.ndarray, distance: float, tilt_deg: float, azimuth_deg: float) -> Pose:
    rot = Rotation.from_euler("z", azimuth_deg, degrees=True) * Rotation.from_euler("x", tilt_deg, degrees=True)
    rot = rot * LOOK_DOWN
    return Pose(target - rot.apply([0, 0, distance]), rot.as_quat())


def measure(camera: WristCamera, truth: Pose, marker_id: int, frames: int, repeats: int) -> dict:
    detector = MarkerDetector()
    render_s, detect_s, errors, missed = [], [], [], 0
    for view in VIEWS:
        pose = view_pose(truth.position, *view)
        for _ in range(repeats):
            start = time.process_time()
            images = [camera.render(pose) for _ in range(frames)]
            render_s.append((time.process_time() - start) / frames)
            start = time.process_time()
            seen = detector.observe(images)
            detect_s.append((time.process_time() - start) / frames)
        if marker_id in seen:
            errors.append(seen[marker_id].pose.distance_to(truth))
        else:
            missed += 1
    errors = np.array(errors).reshape(-1, 2)
    return dict(render=statistics.median(render_s), detect=statistics.median(detect_s), errors=errors,
                missed=missed)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", nargs="+", default=["640x480", "424x240", "320x240"])
    parser.add_argument("--repeats", type=int, default=3, help="timed renders per viewpoint")
    args = parser.parse_args()
    client = p.connect(p.DIRECT)
    top, side = build_cell(client)
    truth = marker_pose_ground_truth(client, top)
    print(f"{len(VIEWS)} viewpoints at 0.3-0.5 m, 30 mm tag; times: median CPU time per frame "
          "(process_time, so other load on the machine does not inflate them)")
    print(f"{'size':>8} {'noise':>6} {'render ms':>10} {'detect ms':>10} {'total ms':>9} {'missed':>6} "
          f"{'pos mean/max mm':>16} {'ang mean/max deg':>17}")
    for size in args.sizes:
        width, height = (int(v) for v in size.split("x"))
        for noisy in (False, True):
            camera = WristCamera(client, width, height, markers=[top, side], rgb_noise_std=4.0 * noisy,
                                 depth_noise_std_m=0.001 * noisy, seed=0)
            r = measure(camera, truth, top.marker_id, frames=3 if noisy else 1, repeats=args.repeats)
            e = r["errors"]
            pos = f"{e[:, 0].mean() * 1e3:.3f}/{e[:, 0].max() * 1e3:.3f}" if len(e) else "-"
            ang = f"{e[:, 1].mean():.3f}/{e[:, 1].max():.3f}" if len(e) else "-"
            print(f"{size:>8} {'yes' if noisy else 'no':>6} {r['render'] * 1e3:10.1f} {r['detect'] * 1e3:10.1f} "
                  f"{(r['render'] + r['detect']) * 1e3:9.1f} {r['missed']:6d} {pos:>16} {ang:>17}")
    p.disconnect(client)


if __name__ == "__main__":
    main()
