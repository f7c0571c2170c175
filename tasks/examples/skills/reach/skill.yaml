# A small example skill: a straight minimum-jerk reach with the gripper open, for the example tasks.
# The demonstrations are analytic (make_demos.py); a real skill has kinesthetic demonstrations instead.
name: reach
description: move the open gripper to a goal pose
encoder: dmp
gripper_scale: unit
demos: demos
duration: 2.0
dt: 0.02
