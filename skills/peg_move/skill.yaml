# MOVE for the peg-in-ring task: a straight minimum-jerk motion of the tool (pointing down) to a goal.
# Taught from four analytic demonstrations (make_demos.py: down, up, along x, along y; 2 cm in 1 s);
# the rotation/shape-scaling DMP (rdmp) maps the demonstrated straight line onto any start and goal.
name: peg_move
description: straight minimum-jerk move of the tool, pointing down (approach, insert, retract, realign)
encoder: rdmp
gripper_scale: unit
demos: demos
duration: 1.0
dt: 0.02
# meant to touch: the insertion presses the peg into the ring (the task watches the force itself)
contact: off
