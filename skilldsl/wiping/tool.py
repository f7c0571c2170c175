"""The wiping tool: a compliant wiper bar fixed below the gripper, in contact with the table at its pad.

The bar is a separate rigid body welded to the gripper base (the link beyond the wrist F/T sensor), so the
sensor measures every force on it: table contact, parts it pushes, a person's hand. Its pad is soft (a
sponge): PyBullet's contact stiffness and damping on the bar make the contact force grow with the
compression, about ``stiffness`` [N/m] (10 N at 3 mm with the default), which is what lets a position-
controlled arm regulate a contact force.

Geometry in the TCP frame (z out of the gripper, towards the table when the tool points down): the pad's
bottom face is :data:`PAD_OFFSET` [m] beyond the TCP, the bar is ``length`` long along the TCP y axis and
``thickness`` wide along the TCP x axis, so it sweeps along TCP x. The bar's own weight is not part of the
sensor's tool model: :class:`~skilldsl.wiping.force.ContactForceController` tares it away before contact.
"""

from __future__ import annotations

from dataclasses import dataclass

from skilldsl.geometry import Pose

#: Pad bottom face in the TCP frame [m]: 3.5 cm beyond the TCP (3 cm below the fingertips of the open hand).
PAD_OFFSET = 0.035


@dataclass(frozen=True)
class WiperSpec:
    """Wiper bar size [m] (``length`` across the wiping direction), mass [kg], pad contact stiffness [N/m],
    damping [N s/m] and friction with the table."""

    length: float = 0.12
    thickness: float = 0.03
    height: float = 0.025
    mass: float = 0.1
    stiffness: float = 3000.0
    damping: float = 150.0
    friction: float = 0.3
    color: tuple[float, float, float, float] = (0.2, 0.6, 0.9, 1.0)


def pad_to_tcp(pad: Pose) -> Pose:
    """TCP pose that puts the pad's bottom centre at ``pad`` (same orientation)."""
    return pad.translated([0.0, 0.0, -PAD_OFFSET], frame="local")


def tcp_to_pad(tcp: Pose) -> Pose:
    """Pose of the pad's bottom centre for a TCP at ``tcp``."""
    return tcp.translated([0.0, 0.0, PAD_OFFSET], frame="local")


class Wiper:
    """A wiper bar of ``spec`` welded to ``robot``'s gripper base (a :class:`~skilldsl.sim.PyBulletRobot`)."""

    def __init__(self, robot, spec: WiperSpec | None = None) -> None:
        self.spec = s = spec or WiperSpec()
        world = robot.world
        # bar centre in the TCP frame: half its height above the pad face
        start = robot.tcp_pose() * Pose([0.0, 0.0, PAD_OFFSET - s.height / 2])
        shape = world.box_shape((s.thickness / 2, s.length / 2, s.height / 2), s.color)
        self.body = world.add_body(shape, start.position.tolist(), start.quaternion.tolist(), s.mass)
        world.set_dynamics(self.body, contactStiffness=s.stiffness, contactDamping=s.damping,
                           lateralFriction=s.friction)
        world.ignore_collisions(robot.arm.body, self.body)
        self.constraint = world.weld(robot.arm.body, robot.arm.joints.flange_link, self.body, start, 2000.0)
