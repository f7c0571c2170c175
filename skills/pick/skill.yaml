name: pick
description: >-
  Approach the container from the observation pose and grasp it from above (TCP on the container's axis,
  5.5 cm above its bottom, fingers across the container away from its tag tab); the gripper closes at the
  end. Demonstrated in the simulated cell by `skilldsl demos generate pick` (9 demonstrations, 50 Hz).
encoder: dmp
dt: 0.02
encoders:
  # more components than the study's three (Table I) for a motion in stages (transfer, stop above, descent,
  # hold while the gripper closes); with EM started per phase slice (init: phase, the default) the mixture
  # keeps the hold at the grasp pose.
  gmr: {n_components: 6}
  # reg_covar 1e-4 (a 1 cm floor under every variance) rather than 1e-6: with near-singular covariances the
  # product of the two frames' Gaussians bent the path up to 1.3 cm above a high start, out of the arm's reach
  # (dev split, 50 PICK trials: 3 refused before they moved at 1e-6, none at 1e-4; docs/encoders.md)
  tpgmm: {n_components: 6, reg_covar: 1.0e-4}
# ends within this of its goal or fails: every run of a successful dev episode (task campaign, all encoders)
# ended within 2.4 mm / 1 deg (docs/language.md, "Where a skill's motion ended")
tolerance: {position: 0.005, angle_deg: 3}
# the fingers may brush the container on their way down to it (up to 13.3 N in successful dev episodes, rdmp):
# a harder touch before they close fails the grasp
contact: 20
