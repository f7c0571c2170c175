"""The initial BLS data set of the peg-in-ring task, collected as the paper does (experiment B, step 2).

The peg is inserted from points ``radius`` (2 mm) from the true ring centre at ``angles`` evenly spaced
directions; each contact gives one sample: the policy's inputs (the task's own input expressions, evaluated
on the robot right after the contact, exactly as its ``predict`` node would) and, as the label, the true
offset from the insertion point to the ring centre. This is the only place where the ring's true position is
used to make data, as in the paper (a calibration run by the experimenter).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from skilldsl.assembly.geometry import RING_XY
from skilldsl.assembly.motions import insert
from skilldsl.nodes.bls import save_policy_data
from skilldsl.nodes.context import RunContext


def policy_inputs(task, policy: str, robot, params: dict[str, Any]) -> np.ndarray:
    """The input row of ``policy`` of ``task`` evaluated now on ``robot`` (same expressions as ``predict``)."""
    from skilldsl.lang.evaluate import evaluate

    declaration = task.policy(policy)
    env = RunContext(robot, params=dict(params)).environment()
    parts = [np.atleast_1d(np.asarray(evaluate(expr, env), dtype=float)).ravel() for expr in declaration.inputs]
    return np.concatenate(parts)


def insertion_sample(task, params: dict[str, Any], start_xy, seed: int, ring_xy=RING_XY,
                     policy: str = "ring") -> tuple[np.ndarray, np.ndarray, bool]:
    """One insertion from above ``start_xy`` in a fresh cell: (inputs, true offset to the centre, contact)."""
    from skilldsl.assembly.scene import peg_ring_scene
    from skilldsl.launch.robots import robot_kind
    from skilldsl.sim.description import load_robot

    robot = robot_kind("pybullet").build(peg_ring_scene(start_xy, ring_xy), seed, load_robot())
    try:
        result = insert(robot, params["insert_depth"], params["insert_time"], params["h1"])
        x = policy_inputs(task, policy, robot, params)
        offset = np.asarray(ring_xy, dtype=float) - result.tcp.position[:2]
        return x, offset, result.contact and not result.tcp.position[2] < params["inserted_z"]
    finally:
        robot.close()


def collect_initial_dataset(task, params: dict[str, Any], angles: int = 12, radius: float = 0.002,
                            seed: int = 0, ring_xy=RING_XY, policy: str = "ring") -> tuple[np.ndarray, np.ndarray]:
    """Samples (X, Y) from insertions ``radius`` [m] from the true centre at ``angles`` directions."""
    X, Y = [], []
    for k in range(angles):
        angle = 2 * np.pi * k / angles
        start = np.asarray(ring_xy) + radius * np.array([np.cos(angle), np.sin(angle)])
        x, y, contact = insertion_sample(task, params, start, seed * 1000 + k, ring_xy, policy)
        if not contact:
            raise RuntimeError(f"calibration insertion at {radius * 1000:.1f} mm, {np.degrees(angle):.0f} deg "
                               "made no failed contact: the clearance is larger than the calibration radius")
        X.append(x)
        Y.append(y)
    return np.vstack(X), np.vstack(Y)


def write_initial_dataset(task_path: str | Path, out: str | Path | None = None, angles: int = 12,
                          seed: int = 0) -> Path:
    """Collect the initial data set for the task at ``task_path`` and write it where its policy's ``data``
    points (or to ``out``)."""
    from skilldsl.compiler.tree import compile_task
    from skilldsl.lang.loader import parse_file

    task = parse_file(task_path)  # parsed, not validated: the data file may not exist yet
    params = compile_task(task).params
    declaration = task.policy("ring")
    X, Y = collect_initial_dataset(task, params, angles=angles, seed=seed)
    path = Path(out) if out is not None else Path(task.path).parent / declaration.data
    save_policy_data(path, X, Y, list(declaration.outputs))
    return path
