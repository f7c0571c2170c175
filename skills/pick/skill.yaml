name: pick
description: >-
  Approach the container from the observation pose and grasp it from above (TCP on the container's axis,
  5.5 cm above its bottom, fingers across the container away from its tag tab); the gripper closes at the
  end. Demonstrated in the simulated cell by `skilldsl demos generate pick` (9 demonstrations, 50 Hz).
encoder: gmr
dt: 0.02
encoders:
  # six components (the study's Table I has three) keep the final descent sharp enough that the gripper
  # closes only once the TCP is within a few millimetres of the grasp pose
  gmr: {n_components: 6}
