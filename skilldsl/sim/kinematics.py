"""The kinematics of the cell's arm, described by a robot file (:mod:`skilldsl.sim.description`).

:class:`JointInfo` finds the description's joints and links by name in a loaded body. :class:`ArmKinematics`
is a private, physics-free copy of the arm in its own DIRECT client, for inverse and forward kinematics that
never disturb the simulated world: IK with the joint limits and a null-space rest pose (the robot file's
``rest_q``, by default its home: what keeps a redundant arm such as the 7-joint Panda in one posture family),
refined until forward kinematics confirms the pose.

The tool centre point (TCP) sits at the description's TCP offset in the TCP link's frame (the xArm6: 16 cm
along the flange z axis, between the finger pads; the TCP z axis points out of the gripper).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pybullet as p
import pybullet_data

from skilldsl.geometry import (
    Pose,
    quaternion_conjugate,
    quaternion_multiply,
    quaternion_rotate,
    rotation_vector,
    vector_norm,
)
from skilldsl.sim.description import RobotDescription, load_robot
from skilldsl.sim.world import quiet_stderr

#: Damping of the IK's Gauss-Newton polish steps (J^T (J J^T + D)^-1 e).
_POLISH_DAMPING = 1e-4 * np.eye(6)
#: the last answer is the answer again for the same target when it lies this close to the seed [rad, every joint]
_REUSE_WITHIN_RAD = 0.05


@dataclass(frozen=True)
class JointInfo:
    """Indices and limits of the arm, found by joint name in a loaded body."""

    arm: tuple[int, ...]             # PyBullet joint indices of the arm joints, base to flange
    gripper: tuple[int, ...]         # every gripper joint (the xArm6: a drive and five mimics)
    movable: tuple[int, ...]         # every non-fixed joint, in index order (the IK's DOF order)
    flange_joint: int
    flange_link: int                 # the TCP link
    tool: tuple[int, ...]            # links beyond the F/T joint: its child first, then its descendants
    finger_links: tuple[int, int]
    lower: np.ndarray                # arm joint limits [rad]
    upper: np.ndarray
    max_velocity: np.ndarray         # arm joint speed limits [rad/s]
    max_effort: np.ndarray           # arm joint torque limits [N m]

    @classmethod
    def discover(cls, body: int, client: int, description: RobotDescription) -> JointInfo:
        names, kinds, lower, upper, vmax, effort = {}, {}, {}, {}, {}, {}
        links, parents = {}, {}
        for j in range(p.getNumJoints(body, physicsClientId=client)):
            info = p.getJointInfo(body, j, physicsClientId=client)
            name = info[1].decode()
            names[name], kinds[j] = j, info[2]
            lower[j], upper[j], effort[j], vmax[j] = info[8], info[9], info[10], info[11]
            links[info[12].decode()] = j
            parents[j] = info[16]
        d = description
        missing = [n for n in (*d.arm_joints, *d.gripper_joints, d.ft_joint) if n not in names]
        if missing:
            raise RuntimeError(f"{d.urdf} lacks joints {missing}")
        arm = tuple(names[n] for n in d.arm_joints)
        given = d.limits
        return cls(
            arm=arm,
            gripper=tuple(names[n] for n in d.gripper_joints),
            movable=tuple(j for j in sorted(kinds) if kinds[j] != p.JOINT_FIXED),
            flange_joint=names[d.ft_joint],
            flange_link=links[d.tcp_link],
            tool=_descendants(names[d.ft_joint], parents),
            finger_links=(links[d.finger_links[0]], links[d.finger_links[1]]),
            lower=np.array(given.lower or [lower[j] for j in arm]),
            upper=np.array(given.upper or [upper[j] for j in arm]),
            max_velocity=np.array(given.velocity or [vmax[j] for j in arm]),
            max_effort=np.array(given.effort or [effort[j] for j in arm]),
        )


def link_names(body: int, client: int) -> dict[int, str]:
    """Link index -> link name of every link of ``body`` (the base, -1, is not among them)."""
    return {j: p.getJointInfo(body, j, physicsClientId=client)[12].decode()
            for j in range(p.getNumJoints(body, physicsClientId=client))}


def _descendants(link: int, parents: dict[int, int]) -> tuple[int, ...]:
    """``link`` and every link below it, in index order after it (a link's index is its parent joint's)."""
    below = [link]
    for j in sorted(parents):
        if parents[j] in below:
            below.append(j)
    return tuple(below)


class ArmKinematics:
    """Inverse and forward kinematics of the TCP on a private copy of the arm (its own DIRECT client).

    ``ik`` calls PyBullet's damped-least-squares solver with the joint limits, joint ranges and the
    null-space rest pose (``rest_q``), seeded with ``seed``; it repeats from its own answer until the forward
    kinematics match the target within ``tol_m`` / ``tol_rad`` or ``refinements`` run out, and clips to the
    joint limits. Position errors [m] and orientation errors [rad] of the answer are returned with it.
    """

    def __init__(self, rest_q: np.ndarray | None = None, tcp_offset: Pose | None = None, max_iterations: int = 8,
                 refinements: int = 4, tol_m: float = 1e-4, tol_rad: float = 1e-3,
                 description: RobotDescription | None = None) -> None:
        self.description = description = description or load_robot()
        rest_q = description.rest_q if rest_q is None else rest_q
        tcp_offset = description.tcp_offset if tcp_offset is None else tcp_offset
        self.client = p.connect(p.DIRECT)
        p.setAdditionalSearchPath(pybullet_data.getDataPath(), physicsClientId=self.client)
        # Kinematics needs neither meshes nor collision shapes (inertias and link frames come from the URDF's
        # own tags): without them the load takes ~0.03 s instead of ~0.35 s, and IK, FK and Jacobians are
        # bit-identical.
        with quiet_stderr():
            self.body = p.loadURDF(description.urdf, description.base.position.tolist(),
                                   description.base.quaternion.tolist(), useFixedBase=True,
                                   flags=p.URDF_IGNORE_VISUAL_SHAPES | p.URDF_IGNORE_COLLISION_SHAPES,
                                   physicsClientId=self.client)
        self.joints = JointInfo.discover(self.body, self.client, description)
        self.tcp_offset = tcp_offset
        self.rest_q = np.asarray(rest_q, dtype=float)
        self.max_iterations, self.refinements = max_iterations, refinements
        self.tol_m, self.tol_rad = tol_m, tol_rad
        n = len(self.joints.movable)
        self._arm_slots = [self.joints.movable.index(j) for j in self.joints.arm]
        self._lower, self._upper = np.full(n, -np.pi), np.full(n, np.pi)
        self._lower[self._arm_slots], self._upper[self._arm_slots] = self.joints.lower, self.joints.upper
        gripper_slots = [self.joints.movable.index(j) for j in self.joints.gripper]
        self._lower[gripper_slots], self._upper[gripper_slots] = description.gripper_range()
        self._ranges = self._upper - self._lower
        self._rest = np.zeros(n)
        self._rest[self._arm_slots] = self.rest_q
        self._null_space = {"lowerLimits": self._lower.tolist(), "upperLimits": self._upper.tolist(),
                            "jointRanges": self._ranges.tolist(), "restPoses": self._rest.tolist()}
        dyn = p.getDynamicsInfo(self.body, self.joints.flange_link, physicsClientId=self.client)
        inertial = Pose(dyn[3], dyn[4])    # link inertial frame in the link frame
        self._tcp_in_com = (inertial.inverse() * tcp_offset).position.tolist()
        self._tcp_position, self._tcp_quaternion = tcp_offset.position, tcp_offset.quaternion
        self._last: tuple[np.ndarray, np.ndarray, np.ndarray, float, float] | None = None

    def fk(self, q: np.ndarray) -> Pose:
        """TCP pose in the base frame for arm joint angles ``q`` (one per arm joint) [rad]."""
        return Pose(*self._fk(q))

    def _fk(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(TCP position, TCP quaternion xyzw) for ``q``: the IK's hot path, in plain numpy."""
        p.resetJointStatesMultiDof(self.body, self.joints.arm, [[float(a)] for a in q], physicsClientId=self.client)
        state = p.getLinkState(self.body, self.joints.flange_link, computeForwardKinematics=True,
                               physicsClientId=self.client)
        position, quaternion = np.asarray(state[4]), np.asarray(state[5])
        tcp_position = position + quaternion_rotate(quaternion, self._tcp_position)
        return tcp_position, quaternion_multiply(quaternion, self._tcp_quaternion)

    def ik(self, target: Pose, seed: np.ndarray) -> tuple[np.ndarray, float, float]:
        """Arm joint angles (one per arm joint) reaching the TCP ``target``, and their position [m] and angle
        [rad] errors.

        One PyBullet null-space solve (joint limits, joint ranges, rest pose) chooses the posture near
        ``seed``. Its answer carries a bias from the null-space term and PyBullet's fixed damping converges
        slowly near stretched postures, so damped Gauss-Newton steps on the TCP Jacobian, clipped to the
        joint limits, polish it until forward kinematics agree with the target.

        The same target as the last solve's, from a seed near its answer, gets that answer without solving
        again: a streamed trajectory's first sample is the previous segment's last (the wiping task plans a
        two-sample segment every control step).
        """
        last = self._last
        if (last is not None and np.array_equal(last[0], target.position) and np.array_equal(last[1], target.quaternion)
                and np.max(np.abs(last[2] - seed)) < _REUSE_WITHIN_RAD):
            return last[2].copy(), last[3], last[4]
        q, pos_err, ang_err = self._solve(target, seed)
        self._last = (target.position.copy(), target.quaternion.copy(), q.copy(), pos_err, ang_err)
        return q, pos_err, ang_err

    def _solve(self, target: Pose, seed: np.ndarray) -> tuple[np.ndarray, float, float]:
        flange_q = quaternion_multiply(target.quaternion, quaternion_conjugate(self._tcp_quaternion))
        flange_p = target.position - quaternion_rotate(flange_q, self._tcp_position)
        current = self._rest.copy()
        current[self._arm_slots] = seed
        solution = p.calculateInverseKinematics(
            self.body, self.joints.flange_link, flange_p.tolist(), flange_q.tolist(), **self._null_space,
            currentPositions=current.tolist(), maxNumIterations=self.max_iterations, residualThreshold=1e-7,
            physicsClientId=self.client)
        q = np.clip(np.asarray(solution)[self._arm_slots], self.joints.lower, self.joints.upper)
        return self._polish(q, target.position, target.quaternion)

    def _polish(self, q: np.ndarray, position: np.ndarray, quaternion: np.ndarray) -> tuple[np.ndarray, float, float]:
        damping = _POLISH_DAMPING     # of the 6 x 6 task-space system J J^T, whatever the arm's joints
        for iteration in range(self.refinements + 1):
            error = self._pose_error(q, position, quaternion)
            pos_err, ang_err = vector_norm(error[:3]), vector_norm(error[3:])
            if (pos_err < self.tol_m and ang_err < self.tol_rad) or iteration == self.refinements:
                break
            jac = self.jacobian(q)
            step = jac.T @ np.linalg.solve(jac @ jac.T + damping, error)
            q = np.clip(q + step, self.joints.lower, self.joints.upper)
        return q, pos_err, ang_err

    def _pose_error(self, q: np.ndarray, position: np.ndarray, quaternion: np.ndarray) -> np.ndarray:
        """[target - FK position; rotation vector of target * FK^-1] (base frame) at ``q``."""
        pos, quat = self._fk(q)
        rotation_error = rotation_vector(quaternion_multiply(quaternion, quaternion_conjugate(quat)))
        return np.concatenate([position - pos, rotation_error])

    def jacobian(self, q: np.ndarray) -> np.ndarray:
        """6 x n TCP Jacobian [linear; angular] at ``q``, base frame (valid after :meth:`fk` at ``q``)."""
        full = self._rest.copy()
        full[self._arm_slots] = q
        zeros = [0.0] * len(full)
        linear, angular = p.calculateJacobian(self.body, self.joints.flange_link, self._tcp_in_com,
                                              full.tolist(), zeros, zeros, physicsClientId=self.client)
        return np.vstack([np.asarray(linear)[:, self._arm_slots], np.asarray(angular)[:, self._arm_slots]])

    def error(self, q: np.ndarray, target: Pose) -> tuple[float, float]:
        """(position [m], angle [rad]) between FK(``q``) and ``target``."""
        error = self._pose_error(q, target.position, target.quaternion)
        return vector_norm(error[:3]), vector_norm(error[3:])

    def close(self) -> None:
        if self.client >= 0:
            p.disconnect(physicsClientId=self.client)
        self.client = -1
