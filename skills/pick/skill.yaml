name: pick
description: >-
  Approach the container from the observation pose and grasp it from above (TCP on the container's axis,
  5.5 cm above its bottom, fingers across the container away from its tag tab); the gripper closes at the
  end. Demonstrated in the simulated cell by `skilldsl demos generate pick` (9 demonstrations, 50 Hz).
encoder: dmp
dt: 0.02
encoders:
  # more components than the study's three (Table I) for a motion in stages (transfer, stop above, descent).
  # Even so GMR's phase mean closes the gripper ~3 cm above the grasp pose; DMP (the default here, and in
  # tasks/pour_drink.task) converges onto the goal along a vertical descent.
  gmr: {n_components: 6}
