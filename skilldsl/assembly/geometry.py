"""The peg-in-ring cell's geometry: where the ring stands, the heights the task and the experiment use.

The peg (38 mm, chamfered) and the ring (40 mm hole) are the scene's tool and ring
(:mod:`skilldsl.assembly.scene`, built by the simulated cell from its scene file), of the shapes
:data:`skilldsl.scenes.shapes.PEG` and :data:`~skilldsl.scenes.shapes.RING`. The peg tip is 40 mm beyond the
TCP.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from skilldsl.geometry import Pose
from skilldsl.scenes.shapes import PEG, RING, PegShape, RingShape

#: TCP orientation with the tool axis pointing straight down (180 deg about x), xyzw
TOOL_DOWN = np.array([1.0, 0.0, 0.0, 0.0])
#: where the experiment puts the ring [m]
RING_XY = (0.40, 0.0)
#: the robot file's posture that seeds the IK of the start pose (fixed there, not the home, which may move, so that
#: the arm's posture over the ring, hence every episode, stays the same); without one the IK starts from home
IK_SEED_POSTURE = "peg_ring"


@dataclass(frozen=True)
class PegRingGeometry:
    """Heights [m] of the TCP that the task and the experiment use, from the shapes.

    ``approach_clearance``: peg tip above the ring top before an insertion; ``inserted_depth``: how far below
    the ring top the tip must get for the peg to count as inserted; the insertion moves the tip
    ``bottom_overtravel`` below the table so that a successful insertion ends in contact with the table
    inside the ring (the success wrench f_d).
    """

    peg: PegShape = PEG
    ring: RingShape = RING
    approach_clearance: float = 0.003
    inserted_depth: float = 0.010
    bottom_overtravel: float = 0.001

    @property
    def approach_z(self) -> float:
        """TCP height before an insertion."""
        return self.ring.height + self.approach_clearance + self.peg.tip_in_tcp

    @property
    def inserted_z(self) -> float:
        """TCP height below which the peg is in the ring."""
        return self.ring.height - self.inserted_depth + self.peg.tip_in_tcp

    @property
    def insert_depth(self) -> float:
        """Descent [m] of one insertion from the approach height."""
        return self.ring.height + self.approach_clearance + self.bottom_overtravel

    def tcp_above(self, xy, z: float | None = None) -> Pose:
        """TCP pose, tool down, above table point ``xy`` at height ``z`` (default: the approach height)."""
        return Pose([float(xy[0]), float(xy[1]), self.approach_z if z is None else z], TOOL_DOWN)
