name: pour
description: >-
  From the aligned pose above the receiving box, tilt the held container about 115 deg so that its rim
  swings over the box centre, and hold it while the particles fall. Demonstrated in the simulated cell by
  `skilldsl demos generate pour` (6 demonstrations, 50 Hz).
encoder: gmr
dt: 0.02
