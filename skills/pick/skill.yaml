name: pick
description: >-
  Approach the container from the observation pose and grasp it from above (TCP on the container's axis,
  5.5 cm above its bottom, fingers across the container away from its tag tab); the gripper closes at the
  end. Demonstrated in the simulated cell by `skilldsl demos generate pick` (9 demonstrations, 50 Hz).
encoder: gmr
dt: 0.02
