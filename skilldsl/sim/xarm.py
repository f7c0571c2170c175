"""The arm of the simulated cell, described by a robot file (:mod:`skilldsl.sim.description`); by default
the UFACTORY xArm6 with its parallel gripper (``skilldsl/robots/xarm6.yaml``, whose URDF is
``xarm/xarm6_with_gripper.urdf`` from pybullet_data).

Two objects: :class:`XArmKinematics` is a private, physics-free copy of the arm in its own DIRECT client, for
inverse and forward kinematics that never disturb the simulated world (IK with joint limits and a null-space
rest pose, refined until forward kinematics confirms the pose); :class:`XArm` is the arm loaded in a
:class:`~skilldsl.sim.world.World`, driven by joint position motors, with the gripper, finger contact sensing
and the wrist force/torque sensor on the flange joint.

Joints and links are discovered by the names the description gives. The tool centre point (TCP) sits at
the description's TCP offset in the TCP link's frame (the xArm6: 16 cm along the flange z axis, between
the finger pads; the flange z axis points out of the gripper).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pybullet as p
import pybullet_data

from skilldsl.geometry import Pose, quaternion_conjugate, quaternion_multiply, quaternion_rotate, rotation_vector
from skilldsl.sim.description import DEFAULT_ARM, RobotDescription, load_robot
from skilldsl.sim.world import World, quiet_stderr

#: The default arm's description (skilldsl/robots/xarm6.yaml).
XARM6 = load_robot(DEFAULT_ARM)


#: Damping of the IK's Gauss-Newton polish steps (J^T (J J^T + D)^-1 e).
_POLISH_DAMPING = 1e-4 * np.eye(6)


@dataclass(frozen=True)
class JointInfo:
    """Indices and limits of the arm, found by joint name in a loaded body."""

    arm: tuple[int, ...]             # PyBullet joint indices of joint1..joint6
    gripper: tuple[int, ...]         # the six gripper joints (drive + mimics)
    movable: tuple[int, ...]         # every non-fixed joint, in index order (the IK's DOF order)
    flange_joint: int
    flange_link: int
    finger_links: tuple[int, int]
    lower: np.ndarray                # arm joint limits [rad]
    upper: np.ndarray
    max_velocity: np.ndarray         # arm joint speed limits [rad/s]
    max_effort: np.ndarray           # arm joint torque limits [N m]

    @classmethod
    def discover(cls, body: int, client: int, description: RobotDescription = XARM6) -> JointInfo:
        names, kinds, lower, upper, vmax, effort = {}, {}, {}, {}, {}, {}
        links = {}
        for j in range(p.getNumJoints(body, physicsClientId=client)):
            info = p.getJointInfo(body, j, physicsClientId=client)
            name = info[1].decode()
            names[name], kinds[j] = j, info[2]
            lower[j], upper[j], effort[j], vmax[j] = info[8], info[9], info[10], info[11]
            links[info[12].decode()] = j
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
            finger_links=(links[d.finger_links[0]], links[d.finger_links[1]]),
            lower=np.array(given.lower or [lower[j] for j in arm]),
            upper=np.array(given.upper or [upper[j] for j in arm]),
            max_velocity=np.array(given.velocity or [vmax[j] for j in arm]),
            max_effort=np.array(given.effort or [effort[j] for j in arm]),
        )


class XArmKinematics:
    """Inverse and forward kinematics of the TCP on a private copy of the arm (its own DIRECT client).

    ``ik`` calls PyBullet's damped-least-squares solver with the joint limits, joint ranges and the
    null-space rest pose (``rest_q``), seeded with ``seed``; it repeats from its own answer until the forward
    kinematics match the target within ``tol_m`` / ``tol_rad`` or ``refinements`` run out, and clips to the
    joint limits. Position errors [m] and orientation errors [rad] of the answer are returned with it.
    """

    def __init__(self, rest_q: np.ndarray | None = None, tcp_offset: Pose | None = None, max_iterations: int = 8,
                 refinements: int = 4, tol_m: float = 1e-4, tol_rad: float = 1e-3,
                 description: RobotDescription = XARM6) -> None:
        self.description = description
        rest_q = description.home_q if rest_q is None else rest_q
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
        """Arm joint angles (6,) reaching the TCP ``target``, and their (position [m], angle [rad]) errors.

        One PyBullet null-space solve (joint limits, joint ranges, rest pose) chooses the posture near
        ``seed``. Its answer carries a bias from the null-space term and PyBullet's fixed damping converges
        slowly near stretched postures, so damped Gauss-Newton steps on the TCP Jacobian, clipped to the
        joint limits, polish it until forward kinematics agree with the target.
        """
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
            pos_err, ang_err = float(np.linalg.norm(error[:3])), float(np.linalg.norm(error[3:]))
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
        return float(np.linalg.norm(error[:3])), float(np.linalg.norm(error[3:]))

    def close(self) -> None:
        if self.client >= 0:
            p.disconnect(physicsClientId=self.client)
        self.client = -1


@dataclass(frozen=True)
class ArmGains:
    """Joint position motor settings: ``kp`` and ``kd`` are PyBullet's normalised position and velocity
    gains; ``gripper_force`` [N m] the torque of each gripper joint motor (sets the finger force)."""

    kp: float = 0.6
    kd: float = 1.0
    gripper_force: float = 1.0
    gripper_speed: float = 1.5         # rad/s of the gripper joints
    finger_friction: float = 1.2


class XArm:
    """The xArm6 + gripper in a :class:`World`: motors, joint sensing, finger contacts, wrist F/T sensor."""

    def __init__(self, world: World, q0: np.ndarray | None = None, gains: ArmGains | None = None,
                 tcp_offset: Pose | None = None, description: RobotDescription = XARM6) -> None:
        self.world, self.client = world, world.client
        self.description = description
        self.gains = gains or ArmGains()
        self.tcp_offset = description.tcp_offset if tcp_offset is None else tcp_offset
        q0 = description.home_q if q0 is None else q0
        self.body = world.load_urdf(description.urdf, description.base.position.tolist(),
                                    description.base.quaternion.tolist(), useFixedBase=True)
        self.joints = JointInfo.discover(self.body, self.client, description)
        self._dof = len(self.joints.arm)
        self._all = list(self.joints.arm) + list(self.joints.gripper)
        self._motor_settings = {"forces": (self.joints.max_effort * description.effort_margin).tolist(),
                                "positionGains": [self.gains.kp] * self._dof,
                                "velocityGains": [self.gains.kd] * self._dof}
        self._gripper_forces = [self.gains.gripper_force] * len(self.joints.gripper)
        for j in self.joints.finger_links:
            p.changeDynamics(self.body, j, lateralFriction=self.gains.finger_friction, spinningFriction=0.002,
                             frictionAnchor=True, physicsClientId=self.client)
        for j in self.joints.gripper:     # the speed limit of the gripper motors (a joint setting, set once)
            p.changeDynamics(self.body, j, maxJointVelocity=self.gains.gripper_speed, physicsClientId=self.client)
        p.enableJointForceTorqueSensor(self.body, self.joints.flange_joint, True, physicsClientId=self.client)
        self.reset(q0, description.gripper_open)

    # -- state ------------------------------------------------------------------------------------------------
    def reset(self, q: np.ndarray, grip_q: float | None = None) -> None:
        """Teleport the joints (setup only, before the episode starts) and hold them there."""
        grip_q = self.description.gripper_open if grip_q is None else grip_q
        for j, angle in zip(self.joints.arm, q, strict=True):
            p.resetJointState(self.body, j, float(angle), physicsClientId=self.client)
        for j in self.joints.gripper:
            p.resetJointState(self.body, j, grip_q, physicsClientId=self.client)
        self.command_arm(np.asarray(q, dtype=float))
        self.command_gripper(grip_q)

    def joint_state(self) -> tuple[np.ndarray, np.ndarray, float]:
        """(arm angles [rad], arm speeds [rad/s], mean gripper angle [rad]) in one query."""
        states = p.getJointStates(self.body, self._all, physicsClientId=self.client)
        n = self._dof
        q = np.array([s[0] for s in states[:n]])
        qd = np.array([s[1] for s in states[:n]])
        grip = float(np.mean([s[0] for s in states[n:]]))
        return q, qd, grip

    def flange_pose(self) -> Pose:
        state = p.getLinkState(self.body, self.joints.flange_link, computeForwardKinematics=True,
                               physicsClientId=self.client)
        return Pose(state[4], state[5])

    def tcp_pose(self) -> Pose:
        """TCP pose from the joint encoders (forward kinematics of the measured joints)."""
        return self.flange_pose() * self.tcp_offset

    # -- commands ------------------------------------------------------------------------------------------
    def command_arm(self, q: np.ndarray, qd: np.ndarray | None = None) -> None:
        """Joint position targets [rad] (with optional feed-forward speeds [rad/s]) for the arm motors."""
        p.setJointMotorControlArray(
            self.body, self.joints.arm, p.POSITION_CONTROL, targetPositions=q.tolist(),
            targetVelocities=[0.0] * self._dof if qd is None else qd.tolist(), **self._motor_settings,
            physicsClientId=self.client,
        )

    def command_gripper(self, q: float) -> None:
        """Target angle [rad] for every gripper joint, at the gripper force and speed limit."""
        self.command_gripper_joints([q] * len(self.joints.gripper))

    def hold_gripper(self, squeeze: float = 0.0) -> np.ndarray:
        """Hold each gripper joint at its own measured angle plus ``squeeze`` [rad] (towards closed); returns
        the targets. The six joints of PyBullet's gripper are independent motors (its mimic joints and
        closed four-bar chains are not enforced), so after the fingers stop on an object each joint sits at
        a slightly different angle: one common target would go on driving some of them into the object."""
        states = p.getJointStates(self.body, self.joints.gripper, physicsClientId=self.client)
        targets = np.clip([s[0] + squeeze for s in states], self.description.gripper_open,
                          self.description.gripper_closed)
        self.command_gripper_joints(targets.tolist())
        return targets

    def command_gripper_joints(self, targets: list[float]) -> None:
        """Target angles [rad] of the six gripper joints (drive + mimics), at the gripper force and speed."""
        p.setJointMotorControlArray(
            self.body, self.joints.gripper, p.POSITION_CONTROL, targetPositions=list(targets),
            forces=self._gripper_forces, physicsClientId=self.client,
        )

    # -- sensing -------------------------------------------------------------------------------------------
    def finger_contacts(self) -> tuple[set[int], set[int]]:
        """Bodies touched by the left and right finger (contact sensing in the finger pads)."""
        left, right = self.joints.finger_links
        touching = []
        for link in (left, right):
            points = p.getContactPoints(bodyA=self.body, linkIndexA=link, physicsClientId=self.client)
            touching.append({c[2] for c in points if c[2] != self.body and c[9] > 0.0})
        return touching[0], touching[1]

    def contact_bodies(self, exclude_links: tuple[int, ...] = ()) -> set[tuple[int, int]]:
        """(body, arm link) pairs in contact with any other body."""
        points = p.getContactPoints(bodyA=self.body, physicsClientId=self.client)
        return {(c[2], c[3]) for c in points if c[2] != self.body and c[3] not in exclude_links}

    def flange_reaction(self) -> np.ndarray:
        """Raw reaction wrench [N, N m] of the flange joint, in the flange frame (PyBullet's convention)."""
        return np.asarray(p.getJointState(self.body, self.joints.flange_joint, physicsClientId=self.client)[2])

    def tool_links(self) -> list[int]:
        """Links beyond the F/T sensor: the gripper base and fingers."""
        return [self.joints.flange_link, *self.joints.gripper]

    def link_masses(self, links: list[int]) -> np.ndarray:
        """Masses [kg] of ``links``."""
        return np.array([p.getDynamicsInfo(self.body, j, physicsClientId=self.client)[0] for j in links])

    def link_coms(self, links: list[int]) -> np.ndarray:
        """World-frame centres of mass [m] (N, 3) of ``links``."""
        states = p.getLinkStates(self.body, links, computeForwardKinematics=True, physicsClientId=self.client)
        return np.array([s[0] for s in states])
