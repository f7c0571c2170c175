"""What the xArm tests share (a module of its own: ``from conftest import`` finds whichever conftest the run
imported last)."""

import numpy as np

#: joint angles 2-6 cm from the xArm6's home pose, so that `home` is a real motion
AWAY_FROM_HOME = np.array([0.05, -0.2, -1.8, 0.0, 2.0, -1.5708])
