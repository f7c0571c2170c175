"""The peg-in-ring cell as a scene: the ring on the table, the peg on the flange, the arm with the peg tip 3 mm
above the ring top straight above a start point, scored by :class:`~skilldsl.assembly.scoring.PegInRing`
(docs/scenes.md, docs/assembly.md).

:func:`peg_ring_scene` writes it for a start point (the experimenter's start position of the paper's
experiment B: above the prior estimate of the ring centre) and the ring's true centre; ``tasks/scenes/
peg_ring.yaml`` is the one of the task's default estimate, straight above the ring (``python -m
skilldsl.assembly.scene`` prints it). The wrench is tared once at rest in free air (the peg's own weight is
not a contact), as one zeroes a real F/T sensor after mounting a tool. The physics runs 150 constraint
iterations a step in this cell (fewer leave the welded peg and the arm millimetres of give under contact, as
large as the clearance itself).
"""

from __future__ import annotations

import sys

from skilldsl.assembly.geometry import IK_SEED_POSTURE, RING_XY, PegRingGeometry
from skilldsl.scenes.fixtures import ComponentSpec, PhysicsSpec, StartSpec, ToolSpec, WeldSpec
from skilldsl.scenes.spec import ObjectSpec, SceneSpec

SOLVER_ITERATIONS = 150
#: one pass over the joints, motors and welds per iteration: the pour cell's four make the arm stiffer than the
#: insertion search was tuned on (a dev trial needed 30 attempts instead of 2)
JOINT_ITERATIONS = 1
RING = "ring"


GEOMETRY = PegRingGeometry()


def peg_ring_scene(start_xy=RING_XY, ring_xy=RING_XY, geometry: PegRingGeometry = GEOMETRY,
                   name: str = "peg_ring") -> SceneSpec:
    """The cell with the ring centred at ``ring_xy`` and the peg starting above ``start_xy`` [m]."""
    peg, ring = geometry.peg, geometry.ring
    start = geometry.tcp_above(start_xy)
    return SceneSpec(
        name,
        objects=(ObjectSpec(RING, "ring", (float(ring_xy[0]), float(ring_xy[1])), radius=ring.inner_radius,
                            outer_radius=ring.outer_radius, height=ring.height),),
        start=StartSpec(tuple(start.position.tolist()), quaternion=tuple(start.quaternion.tolist()),
                        ik_seed=IK_SEED_POSTURE, settle_s=0.2),
        tool=ToolSpec("peg", "peg", mount=peg.top_in_tcp, radius=peg.radius, length=peg.length, chamfer=peg.chamfer,
                      mass=peg.mass, friction=peg.friction, weld=WeldSpec(1e5, erp=1.0), tare=True),
        physics=PhysicsSpec(SOLVER_ITERATIONS, JOINT_ITERATIONS),
        scorer=ComponentSpec("peg_in_ring", {"ring": RING, "inserted_depth": geometry.inserted_depth}))


def main() -> int:
    """Print the scene of the task's default estimate (tasks/scenes/peg_ring.yaml holds it)."""
    from skilldsl.scenes.file import scene_yaml

    sys.stdout.write(scene_yaml(peg_ring_scene()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
