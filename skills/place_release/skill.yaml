name: place_release
description: >-
  The study's PLACE (Table V): lift the grasped container, carry it to the target on the table beside the
  receiving box, lower it until its bottom is 5 mm above the table and let go (the gripper opens at the end).
  PLACE_TO_ALIGN (skills/place) keeps the container in the hand above the box instead. Demonstrated in the
  simulated cell by `skilldsl demos generate place_release` (5 demonstrations, 50 Hz).
encoder: gmr
dt: 0.02
# ends within this of its goal or fails: every run of a successful dev episode (task campaign, all encoders)
# ended within 2.4 mm / 1 deg (docs/language.md, "Where a skill's motion ended")
tolerance: {position: 0.005, angle_deg: 3}
# an unexpected wrist force (beyond the cup's weight) that fails the motion [N]; the release is not read
contact: 5
