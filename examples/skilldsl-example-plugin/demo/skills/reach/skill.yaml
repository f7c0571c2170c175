# A reach taught by three straight demonstrations (written with skilldsl.demos.save_demo), gripper open.
name: reach
description: move the open gripper to a goal pose in a straight line
encoder: straight_line
gripper_scale: unit
demos: demos
duration: 2.0
dt: 0.02
