name: place
description: >-
  Lift the grasped container, carry it and lower it onto the target pose, holding it (PLACE_TO_ALIGN of
  POUR_DRINK: the container upright above the receiving box, ready to pour). Demonstrated in the simulated
  cell by `skilldsl demos generate place` (5 demonstrations, 50 Hz).
encoder: gmr
dt: 0.02
# ends within this of its goal or fails: every run of a successful dev episode (task campaign, all encoders)
# ended within 2.4 mm / 1 deg (docs/language.md, "Where a skill's motion ended")
tolerance: {position: 0.005, angle_deg: 3}
# an unexpected wrist force (beyond the cup's weight) that fails the motion [N]; successful dev runs: <= 3.4 N
contact: 5
