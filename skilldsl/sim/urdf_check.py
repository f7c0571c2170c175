"""A robot description checked against its URDF, before anything moves (see :mod:`skilldsl.sim.description`).

The URDF is loaded in a private DIRECT client. Refused, each at the robot file's line: a URDF that does
not load; a named joint or link it lacks; an arm or gripper joint that does not move; gripper open or
closed values outside its joints' limits; an F/T joint that is not fixed or not between the arm and the TCP;
a TCP link that the arm joints do not all move; home, observation, rest or named postures outside the joint
limits; a wrist camera that, from the observation pose, does not look down onto the table.
"""

from __future__ import annotations

import numpy as np
import pybullet as p
import pybullet_data

from skilldsl.files.datafile import Locator
from skilldsl.geometry import Pose
from skilldsl.sim.world import TABLE_CENTER_XY, TABLE_HALF_EXTENTS, quiet_stderr


class _Urdf:
    """Joint and link names of a loaded URDF and the kinematic tree (link index -> parent link index)."""

    def __init__(self, client: int, body: int):
        self.client, self.body = client, body
        self.joints: dict[str, tuple[int, int]] = {}       # name -> (index, type)
        self.links: dict[str, int] = {p.getBodyInfo(body, physicsClientId=client)[0].decode(): -1}
        self.parent: dict[int, int] = {}
        self.limits: dict[int, tuple[float, float]] = {}
        for j in range(p.getNumJoints(body, physicsClientId=client)):
            info = p.getJointInfo(body, j, physicsClientId=client)
            self.joints[info[1].decode()] = (j, info[2])
            self.links[info[12].decode()] = j
            self.parent[j] = info[16]
            self.limits[j] = (info[8], info[9])

    def ancestors(self, link: int) -> set[int]:
        """The joints between the base and ``link`` (a link's index is its parent joint's)."""
        chain = set()
        while link >= 0:
            chain.add(link)
            link = self.parent[link]
        return chain


def check_robot(description, locator: Locator) -> None:
    """Raise a located :class:`~skilldsl.errors.UserError` for the first thing that cannot work."""
    client = p.connect(p.DIRECT)
    try:
        p.setAdditionalSearchPath(pybullet_data.getDataPath(), physicsClientId=client)
        try:
            with quiet_stderr():
                body = p.loadURDF(description.urdf, description.base.position.tolist(),
                                  description.base.quaternion.tolist(), useFixedBase=True, physicsClientId=client)
        except p.error:
            raise locator.error(("urdf",), f"cannot load {description.urdf!r} (a file beside the robot file or "
                                           "a pybullet_data path)") from None
        urdf = _Urdf(client, body)
        arm = _check_names(description, urdf, locator)
        _check_chain(description, urdf, arm, locator)
        _check_angles(description, urdf, arm, locator)
        _check_camera(description, urdf, arm, locator)
    finally:
        p.disconnect(physicsClientId=client)


def _joint(urdf: _Urdf, name: str, where: tuple, locator: Locator, movable: bool | None) -> int:
    if name not in urdf.joints:
        raise locator.error(where, f"the URDF has no joint {name!r} (joints: {', '.join(urdf.joints)})")
    index, kind = urdf.joints[name]
    if movable is True and kind not in (p.JOINT_REVOLUTE, p.JOINT_PRISMATIC):
        raise locator.error(where, f"joint {name!r} does not move (a fixed joint)")
    if movable is False and kind != p.JOINT_FIXED:
        raise locator.error(where, f"joint {name!r} moves; the F/T sensor is a fixed joint between arm and tool")
    return index


def _link(urdf: _Urdf, name: str, where: tuple, locator: Locator) -> int:
    if name not in urdf.links:
        raise locator.error(where, f"the URDF has no link {name!r} (links: {', '.join(urdf.links)})")
    return urdf.links[name]


def _check_names(description, urdf: _Urdf, locator: Locator) -> list[int]:
    arm = [_joint(urdf, n, ("arm", "joints", i), locator, True) for i, n in enumerate(description.arm_joints)]
    for i, name in enumerate(description.gripper_joints):
        index = _joint(urdf, name, ("gripper", "joints", i), locator, True)
        low, high = urdf.limits[index]
        for key in ("open", "closed"):
            value = getattr(description, f"gripper_{key}")
            if high >= low and not low - 1e-9 <= value <= high + 1e-9:
                raise locator.error(("gripper", key), f"{key} {value:g} is outside the limits of {name} "
                                                      f"({low:g} .. {high:g})")
    for i, name in enumerate(description.finger_links):
        _link(urdf, name, ("gripper", "finger_links", i), locator)
    _joint(urdf, description.ft_joint, ("ft_sensor", "joint"), locator, False)
    _link(urdf, description.tcp_link, ("tcp", "link"), locator)
    return arm


def _check_chain(description, urdf: _Urdf, arm: list[int], locator: Locator) -> None:
    chain = urdf.ancestors(urdf.links[description.tcp_link])
    outside = [n for n, j in zip(description.arm_joints, arm, strict=True) if j not in chain]
    if outside:
        raise locator.error(("tcp", "link"), f"the TCP link {description.tcp_link!r} is outside the arm's chain: "
                                             f"joint(s) {', '.join(outside)} do not move it")
    if urdf.joints[description.ft_joint][0] not in chain:
        raise locator.error(("ft_sensor", "joint"), f"joint {description.ft_joint!r} is not between the arm and "
                                                    f"the TCP link {description.tcp_link!r}")


def _limits(description, urdf: _Urdf, arm: list[int]) -> tuple[np.ndarray, np.ndarray]:
    lower = np.array(description.limits.lower or [urdf.limits[j][0] for j in arm])
    upper = np.array(description.limits.upper or [urdf.limits[j][1] for j in arm])
    return lower, upper


def _check_angles(description, urdf: _Urdf, arm: list[int], locator: Locator) -> None:
    lower, upper = _limits(description, urdf, arm)
    named = [(("arm", key), getattr(description, key)) for key in ("home_q", "observation_q", "rest_q")]
    named += [(("arm", "postures", name), q) for name, q in description.postures.items()]
    for where, q in named:
        bad = [description.arm_joints[k] for k in range(len(q)) if not lower[k] - 1e-9 <= q[k] <= upper[k] + 1e-9]
        if bad:
            raise locator.error(where, f"outside the joint limits at {', '.join(bad)}")


def observation_camera_pose(description, urdf: _Urdf, arm: list[int]) -> Pose:
    for j, angle in zip(arm, description.observation_q, strict=True):
        p.resetJointState(urdf.body, j, float(angle), physicsClientId=urdf.client)
    state = p.getLinkState(urdf.body, urdf.links[description.tcp_link], computeForwardKinematics=True,
                           physicsClientId=urdf.client)
    return Pose(state[4], state[5]) * description.tcp_offset * description.camera_mount


def _check_camera(description, urdf: _Urdf, arm: list[int], locator: Locator) -> None:
    camera = observation_camera_pose(description, urdf, arm)
    axis = camera.rotation.apply([0.0, 0.0, 1.0])      # OpenCV: z is the optical axis
    where = ("camera", "mount")
    seen_from = f"from the observation pose the wrist camera (at {np.round(camera.position, 3).tolist()} m)"
    if axis[2] > -0.2 or camera.position[2] <= 0.0:
        raise locator.error(where, f"{seen_from} does not look down onto the table (optical axis "
                                   f"{np.round(axis, 2).tolist()})")
    hit = camera.position - axis * camera.position[2] / axis[2]
    centre, half = np.array(TABLE_CENTER_XY), np.array(TABLE_HALF_EXTENTS[:2])
    if np.any(np.abs(hit[:2] - centre) > half):
        raise locator.error(where, f"{seen_from} looks at {np.round(hit[:2], 2).tolist()} m, off the table")
