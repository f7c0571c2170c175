name: pour
description: >-
  From the aligned pose above the receiving box, tilt the held container about 115 deg so that its rim
  swings over the box centre, and hold it while the particles fall. Demonstrated in the simulated cell by
  `skilldsl demos generate pour` (6 demonstrations, 50 Hz).
encoder: gmr
dt: 0.02
# ends within this of its goal or fails: every run of a successful dev episode (task campaign, all encoders)
# ended within 2.4 mm / 1 deg (docs/language.md, "Where a skill's motion ended")
tolerance: {position: 0.005, angle_deg: 3}
# an unexpected wrist force (beyond the cup's weight) that fails the motion [N]; successful dev runs: <= 2.2 N
contact: 5
