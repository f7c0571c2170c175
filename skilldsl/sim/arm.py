"""The cell's arm in a :class:`~skilldsl.sim.world.World`, described by a robot file
(:mod:`skilldsl.sim.description`; by default the UFACTORY xArm6 with its parallel gripper,
``skilldsl/robots/xarm6.yaml``): joint position motors, joint sensing, the gripper, finger contact sensing
and the wrist force/torque sensor on the F/T joint. Joints and links are found by the names the description
gives (:class:`~skilldsl.sim.kinematics.JointInfo`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pybullet as p

from skilldsl.geometry import Pose, product_of_quaternions, rotated_vector
from skilldsl.sim.description import RobotDescription, load_robot
from skilldsl.sim.kinematics import JointInfo
from skilldsl.sim.world import World


@dataclass(frozen=True)
class ArmGains:
    """Joint position motor settings: ``kp`` and ``kd`` are PyBullet's normalised position and velocity
    gains; ``gripper_force`` the torque [N m] or force [N] of each gripper joint motor (sets the finger force)."""

    kp: float = 0.6
    kd: float = 1.0
    gripper_force: float = 1.0
    gripper_speed: float | None = 1.5  # of the gripper joints [joint units/s]; None: the URDF's
    finger_friction: float = 1.2


class Arm:
    """An arm + gripper in a :class:`World`: motors, joint sensing, finger contacts, wrist F/T sensor."""

    def __init__(self, world: World, q0: np.ndarray | None = None, gains: ArmGains | None = None,
                 tcp_offset: Pose | None = None, description: RobotDescription | None = None) -> None:
        self.world, self.client = world, world.client
        self.description = description = description or load_robot()
        self.gains = gains or ArmGains()
        self.tcp_offset = description.tcp_offset if tcp_offset is None else tcp_offset
        self._tcp_position = self.tcp_offset.position.tolist()
        self._tcp_quaternion = self.tcp_offset.quaternion.tolist()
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
        if self.gains.gripper_speed is not None:
            # the speed limit of the gripper motors (a joint setting, set once). Not on prismatic fingers:
            # with it PyBullet's reaction on the F/T joint no longer carries the tool (measured on the Panda)
            for j in self.joints.gripper:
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
        """(arm angles [rad], arm speeds [rad/s], mean gripper joint value) in one query."""
        states = p.getJointStates(self.body, self._all, physicsClientId=self.client)
        n = self._dof
        q = np.array([s[0] for s in states[:n]])
        qd = np.array([s[1] for s in states[:n]])
        return q, qd, _mean_position(states[n:])

    def gripper_position(self) -> float:
        """The mean gripper joint value alone (what the control tick reads every 20 ms)."""
        return _mean_position(p.getJointStates(self.body, self.joints.gripper, physicsClientId=self.client))

    def flange_pose(self) -> Pose:
        state = p.getLinkState(self.body, self.joints.flange_link, computeForwardKinematics=True,
                               physicsClientId=self.client)
        return Pose(state[4], state[5])

    def tcp_pose(self) -> Pose:
        """TCP pose from the joint encoders (forward kinematics of the measured joints)."""
        return self.flange_pose() * self.tcp_offset

    def tcp_state(self) -> tuple[tuple[float, float, float], tuple[float, float, float, float]]:
        """:meth:`tcp_pose` to rounding, as plain floats (position, unit xyzw quaternion): the control loop's
        tracking check, every 20 ms, without building poses."""
        state = p.getLinkState(self.body, self.joints.flange_link, computeForwardKinematics=True,
                               physicsClientId=self.client)
        position, norm = state[4], math.sqrt(sum(c * c for c in state[5]))
        quaternion = [c / norm for c in state[5]]      # PyBullet's is unit to about 1e-7
        offset = rotated_vector(quaternion, self._tcp_position)
        return (tuple(a + b for a, b in zip(position, offset, strict=True)),
                product_of_quaternions(quaternion, self._tcp_quaternion))

    # -- commands ------------------------------------------------------------------------------------------
    def command_arm(self, q: np.ndarray, qd: np.ndarray | None = None) -> None:
        """Joint position targets [rad] (with optional feed-forward speeds [rad/s]) for the arm motors."""
        p.setJointMotorControlArray(
            self.body, self.joints.arm, p.POSITION_CONTROL, targetPositions=q.tolist(),
            targetVelocities=[0.0] * self._dof if qd is None else qd.tolist(), **self._motor_settings,
            physicsClientId=self.client,
        )

    def command_gripper(self, q: float) -> None:
        """One target (joint units) for every gripper joint, at the gripper force and speed limit."""
        self.command_gripper_joints([q] * len(self.joints.gripper))

    def hold_gripper(self, squeeze: float = 0.0) -> np.ndarray:
        """Hold each gripper joint at its own measured value plus ``squeeze`` [joint units, >= 0] towards
        closed; returns the targets. PyBullet's gripper joints are independent motors (the xArm6's mimic
        joints and closed four-bar chains are not enforced), so after the fingers stop on an object each
        joint sits at a slightly different value: one common target would go on driving some of them into
        the object."""
        states = p.getJointStates(self.body, self.joints.gripper, physicsClientId=self.client)
        d = self.description
        step = squeeze if d.gripper_closed > d.gripper_open else -squeeze
        targets = np.clip([s[0] + step for s in states], *d.gripper_range())
        self.command_gripper_joints(targets.tolist())
        return targets

    def command_gripper_joints(self, targets: list[float]) -> None:
        """Targets of the gripper joints (one each), at the gripper force and speed."""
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
        """Links beyond the F/T sensor (the gripper base and fingers), the F/T joint's child first."""
        return list(self.joints.tool)

    def link_masses(self, links: list[int]) -> np.ndarray:
        """Masses [kg] of ``links``."""
        return np.array([p.getDynamicsInfo(self.body, j, physicsClientId=self.client)[0] for j in links])

    def flange_pose_and_coms(self, links: list[int]) -> tuple[Pose, list[tuple[float, float, float]]]:
        """The flange pose and the world-frame centres of mass [m] of ``links``, the flange link first, from one
        query (the F/T sensor reads both every control step)."""
        if links[0] != self.joints.flange_link:
            raise ValueError("the first link must be the flange link")
        states = p.getLinkStates(self.body, links, computeForwardKinematics=True, physicsClientId=self.client)
        return Pose(states[0][4], states[0][5]), [s[0] for s in states]

    def link_coms(self, links: list[int]) -> np.ndarray:
        """World-frame centres of mass [m] (N, 3) of ``links``."""
        states = p.getLinkStates(self.body, links, computeForwardKinematics=True, physicsClientId=self.client)
        return np.array([s[0] for s in states])


def _mean_position(states) -> float:
    """Mean joint position of PyBullet joint states: ``np.mean``'s sum and division (the same float) without
    its per-call overhead."""
    return float(np.add.reduce([s[0] for s in states])) / len(states)
