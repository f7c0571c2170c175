name: place
description: >-
  Lift the grasped container, carry it and lower it onto the target pose, holding it (PLACE_TO_ALIGN of
  POUR_DRINK: the container upright above the receiving box, ready to pour). Demonstrated in the simulated
  cell by `skilldsl demos generate place` (5 demonstrations, 50 Hz).
encoder: gmr
dt: 0.02
