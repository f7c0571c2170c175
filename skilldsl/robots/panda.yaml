# yaml-language-server: $schema=../schema/robot.schema.json
# The Franka Emika Panda with its hand (pybullet_data's franka_panda), beside the xArm6 in the same cell:
# the same task files and skill models run on it unchanged (docs/robots.md says how its values were chosen).
name: panda
urdf: franka_panda/panda.urdf               # a pybullet_data path, or a file beside this one
base: {position: [0, 0, 0], rpy_deg: [0, 0, 0]}
arm:
  joints: [panda_joint1, panda_joint2, panda_joint3, panda_joint4, panda_joint5, panda_joint6, panda_joint7]
  # joint limits, speeds and efforts: the URDF's
  effort_margin: 2.0
  # home: the xArm6's home TCP pose, (0.37, 0, 0.53) m pointing down, turned 90 deg about the vertical (so
  # skills taught from the xArm6's home start where they were taught), elbow up; it is also the observation
  # pose and the IK's rest pose, which keeps the 7-joint arm in this posture family
  home_q: [0.0, -0.5493, 0.0, -2.0441, 0.0, 1.4948, -0.7854]
tcp:
  link: panda_hand                          # the hand, after the F/T sensor
  # 12 cm along the hand's z axis, 7.6 mm beyond the fingertips: where the task files put the TCP (for PICK
  # 5.5 cm above a cup's bottom) the fingers grip the cup's upper 2.7 cm and the hand clears its rim by
  # 1.9 cm. At the pads' middle, as on the xArm6, the hand's flat 20 cm underside would sit 4 mm over the
  # rim and hold most of a pour back (21% of the particles in the box on scenario 1, against 100% here)
  offset: {position: [0, 0, 0.12]}
gripper:
  joints: [panda_finger_joint1, panda_finger_joint2]
  finger_links: [panda_leftfinger, panda_rightfinger]
  open: 0.04                                # joint value [m] of each finger fully open
  closed: 0.0                               # and fully closed (the fingers close towards lower values)
  max_gap_m: 0.08                           # finger gap when open
  force: 20.0                               # [N] per finger motor (the URDF's effort)
  # no speed: the URDF's 0.2 m/s (a speed limit set on prismatic fingers breaks PyBullet's F/T reading)
  finger_friction: 1.2
ft_sensor:
  joint: panda_hand_joint                   # fixed joint panda_link8 -> panda_hand
  # torques about the point 16 cm behind the TCP, where the xArm6's flange is: the torques a task was taught
  # with on the xArm6 (the peg-in-ring BLS reads them) mean the same here
  torque_point: [0, 0, -0.16]
camera:
  # the xArm6's mount in the TCP frame, so that from the same home pose the camera sees the same image:
  # 7.5 cm off the gripper axis across the finger plane, 13 cm behind the TCP, tilted 10 deg towards the
  # fingertips
  mount: {position: [0.075, 0, -0.13], rpy_deg: [0, -10, 0]}
  width: 640
  height: 480
  fov_deg: 42
task_parameters:
  # the Panda's wrist (joint 7, 2.61 rad/s rated) is slower than the xArm6's: wipe_table's reach (skill 1)
  # turns it at 2.17 rad/s from experiment 3's start, above the 80% the safety check allows (2.09)
  reach_time: 1.15
