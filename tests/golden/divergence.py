"""Where two CPU kinds part: an episode's stages run on this machine and under the emulated other CPU
(:data:`perturbations.OTHER_CPU`), each in a child process on a fresh copy of the project (models trained
there), and compared stage by stage.

    python tests/golden/divergence.py -o docs/figures/divergence.png --json divergence.json

Stages, each fed the same inputs in both processes, so that a difference is that stage's own:

1. **training**: dmp, rdmp, gmr and tpgmm fitted on the pick skill's demonstrations; the motion each then
   generates from one start to one goal;
2. **rendering**: the wrist camera's RGB-D image of the study's scenario 1 from the look pose;
3. **detection**: the tag poses ArUco finds in the *same* image (this machine's, saved and read back);
4. **IK**: joint solutions of 200 poses in the workspace, from one seed posture;
5. **physics**: the arm driven through one scripted joint motion for 10 s (no perception, no IK in the loop);
6. **the episode**: tasks/pour_drink.task in the study's scenario 1, the whole loop; the TCP every tick.

The figure shows how the TCP's difference grows over the scripted motion and over the episode.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ENCODERS = ("dmp", "rdmp", "gmr", "tpgmm")
#: where the figure draws a difference of exactly zero (a log axis has no zero)
IDENTICAL = 1e-17


# --- the stages, in a child ---------------------------------------------------------------------------------

def _training(root: Path) -> dict[str, np.ndarray]:
    from skilldsl.geometry import Pose
    from skilldsl.skills.folder import Skill

    skill = Skill.load(root / "skills" / "pick")
    start = Pose([0.33, -0.01, 0.55], [1.0, 0.0, 0.0, 0.0])
    goal = Pose([0.42, 0.12, 0.06], [1.0, 0.0, 0.0, 0.0])
    found = {}
    for name in ENCODERS:
        encoder = skill.encoder(name)
        found[f"params/{name}"] = np.concatenate([np.ravel(np.asarray(v, dtype=float))
                                                  for k, v in sorted(vars(encoder).items())
                                                  if k.endswith("_") and _numeric(v)])
        found[f"motion/{name}"] = encoder.generate(start, goal).position
    return found


def _numeric(value) -> bool:
    try:
        return np.asarray(value, dtype=float).size > 0
    except (TypeError, ValueError):
        return False


def _look_robot():
    from skilldsl.sim import PyBulletRobot
    from skilldsl.sim.scene import LOOK_POSE

    robot = PyBulletRobot("scenario1", seed=0)
    q, _, _ = robot.kinematics.ik(LOOK_POSE, robot.description.home_q)
    robot.arm.reset(q)
    return robot


def _rendering_and_detection(reference_image: Path | None) -> dict[str, np.ndarray]:
    from skilldsl.perception.aruco import MarkerDetector

    robot = _look_robot()
    try:
        frame = robot.camera.render(robot.camera.camera_pose(robot.tcp_pose()))
        found = {"render/rgb": frame.rgb.astype(float), "render/depth": frame.depth.astype(float)}
        if reference_image is not None:       # detection on this machine's image, not on our own
            reference = np.load(reference_image)
            frame = dataclasses.replace(frame, rgb=reference["rgb"].astype(np.uint8), depth=reference["depth"])
        detector = MarkerDetector(marker_sizes=robot.scene.marker_sizes())
        for marker, seen in sorted(detector.observe([frame]).items()):
            found[f"detect/{marker}"] = np.concatenate([seen.pose.position, seen.pose.quaternion])
    finally:
        robot.close()
    return found


def _ik() -> dict[str, np.ndarray]:
    from skilldsl.geometry import Pose
    from skilldsl.sim.description import load_robot
    from skilldsl.sim.kinematics import ArmKinematics

    rng = np.random.default_rng(0)
    seed = load_robot().home_q
    kinematics = ArmKinematics()
    try:
        solutions = []
        for _ in range(200):
            target = Pose(rng.uniform([0.25, -0.25, 0.05], [0.5, 0.25, 0.45]), [1.0, 0.0, 0.0, 0.0])
            solutions.append(kinematics.ik(target, seed)[0])
    finally:
        kinematics.close()
    return {"ik/q": np.array(solutions)}


def _physics() -> dict[str, np.ndarray]:
    from skilldsl.sim import PyBulletRobot

    robot = PyBulletRobot("scenario1", seed=0)
    try:
        home = robot.description.home_q
        steps_per_tick = int(round(robot.control_period / robot.config.time_step))
        tcp = []
        for tick in range(500):                          # 10 s at the 20 ms control period
            t = tick * robot.control_period
            robot.arm.command_arm(home + 0.25 * np.sin(0.8 * t + np.arange(len(home))))
            robot.world.step(steps_per_tick)
            tcp.append(robot.arm.tcp_pose().position)
    finally:
        robot.close()
    return {"physics/tcp": np.array(tcp)}


def _episode(root: Path) -> dict[str, np.ndarray]:
    import skilldsl

    tcp = []

    def recorder(robot):
        return lambda t: tcp.append([t, *robot.tcp_pose().position])

    skilldsl.run_task(root / "tasks" / "pour_drink.task", robot="pybullet", scene="scenario1", seed=0,
                      recorder=recorder)
    return {"episode/tcp": np.array(tcp)}


def _child(out: str, root: str, reference_image: str | None) -> int:
    from threadpoolctl import threadpool_limits

    with threadpool_limits(1):
        found = {**_training(Path(root)), **_rendering_and_detection(Path(reference_image) if reference_image else
                                                                     None), **_ik(), **_physics(),
                 **_episode(Path(root))}
    np.savez(out, **{k.replace("/", "|"): v for k, v in found.items()})
    return 0


# --- comparing, in the parent -------------------------------------------------------------------------------

def _run(perturbation, root: Path, out: Path, reference_image: Path | None = None) -> dict[str, np.ndarray]:
    from perturbations import child_env

    command = [sys.executable, str(Path(__file__)), "--child", str(out), "--root", str(root)]
    if reference_image is not None:
        command += ["--reference-image", str(reference_image)]
    done = subprocess.run(command, env=child_env(perturbation), capture_output=True, text=True)
    if done.returncode:
        raise RuntimeError(done.stderr[-4000:])
    with np.load(out) as data:
        return {k.replace("|", "/"): data[k] for k in data.files}


def compare(here: dict[str, np.ndarray], there: dict[str, np.ndarray]) -> dict[str, dict]:
    """Per stage key: the largest absolute difference, the scale of the values, and their shapes."""
    found = {}
    for key in sorted(here.keys() | there.keys()):
        a, b = here.get(key), there.get(key)
        if a is None or b is None or a.shape != b.shape:
            found[key] = {"shape": [None if a is None else list(a.shape), None if b is None else list(b.shape)]}
            continue
        found[key] = {"max_abs": float(np.max(np.abs(a - b))) if a.size else 0.0,
                      "scale": float(np.max(np.abs(a))) if a.size else 0.0,
                      "differing": int(np.count_nonzero(a != b)), "size": int(a.size)}
    return found


def _growth(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The TCP's distance between two runs at each sample, cut to the shorter run."""
    n = min(len(a), len(b))
    return np.linalg.norm(a[:n, -3:] - b[:n, -3:], axis=1)


def figure(here, there, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 3.8))
    for ax, key, title in ((axes[0], "physics/tcp", "scripted joint motion (physics alone)"),
                           (axes[1], "episode/tcp", "POUR_DRINK in scenario 1 (the whole loop)")):
        gap = _growth(here[key], there[key])
        t = here[key][: len(gap), 0] if key == "episode/tcp" else np.arange(len(gap)) * 0.02
        ax.semilogy(t, np.maximum(gap, IDENTICAL), lw=1.2)
        ax.axhline(IDENTICAL, color="0.6", lw=0.8, ls=":")
        ax.text(t[-1], IDENTICAL * 3, "identical bits", ha="right", va="bottom", fontsize=8, color="0.4")
        ax.set_title(title, fontsize=10)
        ax.set_xlabel("robot time [s]")
        ax.set_ylabel("TCP difference [m]")
        ax.grid(True, which="both", alpha=0.3)
    fig.suptitle("This machine against the emulated other CPU (tests/golden/divergence.py)", fontsize=10)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("-o", "--figure", type=Path, help="write the growth figure here (PNG)")
    parser.add_argument("--json", type=Path, help="write the comparison here")
    parser.add_argument("--child", help=argparse.SUPPRESS)
    parser.add_argument("--root", help=argparse.SUPPRESS)
    parser.add_argument("--reference-image", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.child:
        return _child(args.child, args.root, args.reference_image)
    from perturbations import OTHER_CPU, fresh_copy

    with tempfile.TemporaryDirectory(prefix="skilldsl-divergence-") as folder:
        folder = Path(folder)
        here = _run(None, fresh_copy(folder / "here"), folder / "here.npz")
        image = folder / "image.npz"
        np.savez(image, rgb=here["render/rgb"], depth=here["render/depth"])
        there = _run(OTHER_CPU, fresh_copy(folder / "there"), folder / "there.npz", image)
    result = {"condition": {"here": "this machine", "there": OTHER_CPU.name, "env": OTHER_CPU.env},
              "stages": compare(here, there)}
    text = json.dumps(result, indent=1)
    if args.json:
        args.json.write_text(text + "\n")
    print(text)
    if args.figure:
        figure(here, there, args.figure)
    return 0


if __name__ == "__main__":
    sys.path.insert(0, str(HERE))
    sys.exit(main())
