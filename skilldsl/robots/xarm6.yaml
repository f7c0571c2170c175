# yaml-language-server: $schema=../schema/robot.schema.json
# The UFACTORY xArm6 with its parallel gripper, the arm of the simulated cell (docs/robots.md).
name: xarm6
urdf: xarm/xarm6_with_gripper.urdf          # a pybullet_data path, or a file beside this one
base: {position: [0, 0, 0], rpy_deg: [0, 0, 0]}
arm:
  joints: [joint1, joint2, joint3, joint4, joint5, joint6]
  # joint limits, speeds and efforts: the URDF's (give limits: {lower, upper, velocity, effort} to override)
  # motor torque limit as a multiple of the URDF's efforts: 1x cannot hold the stretched arm in PyBullet
  # (its link inertias differ from the real arm's), 2x can, and still lets an obstacle stop the arm
  effort_margin: 2.0
  # home: TCP at (0.37, 0, 0.53) m pointing down, turned 90 deg about the vertical so that the wrist
  # camera's image spans the table's width; it is also the observation pose: from here the camera sees
  # the tags of random scenes (x 0.30-0.48 m, |y| <= 0.22 m)
  home_q: [0.0, -0.0803, -1.9901, 0.0, 2.0704, -1.5708]
  # where cells start: wiping (the tool pointing down 19 cm over the table at (0.31, 0, 0)), peg_ring (the IK
  # seed of the peg over the ring)
  postures: {wiping: [0.0, -0.55, -0.55, 0.0, 1.1, 0.0], peg_ring: [0.0, -0.2816, -1.5455, 0.0, 1.8271, -1.5708]}
tcp:
  link: xarm_gripper_base_link              # the flange link, after the F/T sensor
  offset: {position: [0, 0, 0.16]}          # between the finger pads, along the flange z axis
gripper:
  joints: [drive_joint, left_finger_joint, left_inner_knuckle_joint, right_outer_knuckle_joint,
           right_finger_joint, right_inner_knuckle_joint]
  finger_links: [left_finger, right_finger]
  open: 0.0                                 # joint value [rad] fully open (every gripper joint the same)
  closed: 0.85                              # and fully closed
  max_gap_m: 0.083                          # finger pad gap when open
  force: 1.0                                # [N m] per gripper joint motor
  speed: 1.5                                # [rad/s] of the gripper joints
  finger_friction: 1.2
ft_sensor:
  joint: gripper_fix                        # fixed joint link6 -> gripper base
camera:
  # the wrist camera (OpenCV axes) in the TCP frame: on the side of the gripper base, 7.5 cm off the
  # gripper axis across the finger plane, 13 cm behind the TCP, tilted 10 deg towards the fingertips
  mount: {position: [0.075, 0, -0.13], rpy_deg: [0, -10, 0]}
  # 400x300 finds every tag of the study's and random scenes from the home pose, within 0.6 mm (480x360:
  # 0.5 mm) at 0.7x the observation time (benchmarks/bench_cell_perception.py, docs/performance.md)
  width: 400
  height: 300
  fov_deg: 42                               # vertical field of view (an Intel RealSense D435's colour camera)
