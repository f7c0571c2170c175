# How the virtual teacher demonstrates POUR (docs/teaching.md): `skilldsl demos generate pour`.
# From the aligned pose above the box (PLACE's goal), tilt the held container about the base x axis by about
# 115 deg (rim towards -y, over the box centre: the xArm's comfortable pouring direction, whatever the box's
# yaw), and hold it there while the particles fall.
skill: pour
scene: random
count: 6
stream: 2
vary:
  duration: {uniform: [8 s, 16 s]}
  approach: {uniform: [0.07 m, 0.14 m]}
  bow: {normal: [0 m, 0.03 m]}       # drawn as for every skill (one person's style); the pour has no bow
  tilt: {around: 115, spread: 6}     # [deg]
params:
  grasp: "pose(container).offset(0, 0, 0.055).rotate(x, 180 deg)"
  align: "pose(pose(drop_box).position + (0, 0.05, 0.22), (180 deg, 0 deg, 0 deg))"
  goal: "align.rotate_world(x, tilt * 1 deg)"
wobble: {position: 0.4 mm, angle: 0.25 deg}
setup:
  - {move: "grasp.offset_world(0, 0, 0.12)", duration: 3 s}
  - {move: grasp, duration: 2 s}
  - gripper: close
  - {move: ["tcp().offset_world(0, 0, 0.15)", "align.offset_world(0, 0, 0.08)", align], duration: 5 s}
demonstration:
  duration: duration
  path:
    - {through: [start, {between: [start, goal], turn: 0.35, lift: "0.3 * approach"}, goal]}
  dwell: {time: 1 s, gripper: hold}
after:
  - wait: 1.5 s          # let the particles settle
success:
  - {poured: container, into: drop_box}
