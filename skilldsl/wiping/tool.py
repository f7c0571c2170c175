"""The wiping tool's geometry, as the leaves use it: where the pad is for a TCP pose, and back.

The wiper is a bar welded below the gripper (the scene's ``tool``: :data:`skilldsl.wiping.scene.WIPER`), beyond
the wrist F/T sensor, so the sensor measures every force on it: table contact, parts it pushes, a person's
hand. Its pad is soft (a sponge: the tool's ``contact`` stiffness and damping make the contact force grow with
the compression, 10 N at 3 mm), which is what lets a position-controlled arm regulate a contact force.

Geometry in the TCP frame (z out of the gripper, towards the table when the tool points down): the pad's
bottom face is :data:`PAD_OFFSET` [m] beyond the TCP, the bar lies along the TCP y axis, so it sweeps along TCP
x. The bar's own weight is not part of the sensor's tool model:
:class:`~skilldsl.wiping.force.ContactForceController` tares it away before contact.
"""

from __future__ import annotations

from skilldsl.geometry import Pose

#: Pad bottom face in the TCP frame [m]: 3.5 cm beyond the TCP (3 cm below the fingertips of the open hand).
PAD_OFFSET = 0.035


def pad_to_tcp(pad: Pose) -> Pose:
    """TCP pose that puts the pad's bottom centre at ``pad`` (same orientation)."""
    return pad.translated([0.0, 0.0, -PAD_OFFSET], frame="local")


def tcp_to_pad(tcp: Pose) -> Pose:
    """Pose of the pad's bottom centre for a TCP at ``tcp``."""
    return tcp.translated([0.0, 0.0, PAD_OFFSET], frame="local")
