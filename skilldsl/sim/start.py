"""Where the simulated arm starts in a scene (its ``start``: :class:`skilldsl.scenes.fixtures.StartSpec`).

A start with a ``posture`` is one the arm is built in: the robot file's joint angles of that name, or where the
robot file has none, the IK of the start pose from home. A start pose without a posture is reached once the
scene has settled, as an experimenter jogs an arm to a start position: the IK of the pose from the robot file's
posture ``ik_seed`` (or home), set by teleporting the arm there (:meth:`skilldsl.sim.arm.Arm.reset`).
"""

from __future__ import annotations

import numpy as np

from skilldsl.scenes.spec import SceneSpec
from skilldsl.sim.description import RobotDescription
from skilldsl.sim.kinematics import ArmKinematics

#: how far [m] the IK of a scene's start pose may leave the TCP from it
START_TOLERANCE_M = 1e-4


def start_joints(spec: SceneSpec, description: RobotDescription, kinematics: ArmKinematics) -> np.ndarray:
    """The joint angles the arm is built in for scene ``spec``: the robot file's posture ``start.posture``
    (where it has none, the IK of the start pose from home), else home (a start pose without a posture is
    reached once the scene has settled: :func:`placed_joints`)."""
    start = spec.start
    if start is None or start.posture is None:
        return description.home_q
    named = description.posture(start.posture)
    return named if named is not None else _reach(spec, description, kinematics, description.home_q)


def placed_joints(spec: SceneSpec, description: RobotDescription, kinematics: ArmKinematics) -> np.ndarray | None:
    """The joint angles the arm is placed in once the scene has settled, as an experimenter jogs it to a start
    position: the IK of a start pose given without a posture, from the robot file's posture ``start.ik_seed``
    (or home); None when the arm starts where it was built."""
    start = spec.start
    if start is None or start.posture is not None:
        return None
    seed = description.posture(start.ik_seed) if start.ik_seed else None
    return _reach(spec, description, kinematics, description.home_q if seed is None else seed)


def _reach(spec: SceneSpec, description: RobotDescription, kinematics: ArmKinematics, seed) -> np.ndarray:
    q, error, _ = kinematics.ik(spec.start.pose(), seed)
    if error > START_TOLERANCE_M:
        raise ValueError(f"scene {spec.name!r}: the start pose is out of reach of arm {description.name} "
                         f"({error * 1000:.2f} mm)")
    return q
