# How the virtual teacher demonstrates PLACE (PLACE_TO_ALIGN of POUR_DRINK; docs/teaching.md):
# `skilldsl demos generate place`. Holding the container from the grasp, lift it, carry it over the box and
# lower it to the aligned pose: the TCP 5 cm off the box's bottom centre towards +y and 22 cm above it (the
# container upright, its bottom 10 cm above the rim), pointing down, x along the base x axis; keep holding.
skill: place
scene: random
count: 5
stream: 1
vary:
  duration: {uniform: [8 s, 16 s]}
  approach: {uniform: [0.07 m, 0.14 m]}
  bow: {normal: [0 m, 0.03 m]}
wobble: {position: 0.4 mm, angle: 0.25 deg}
params:
  grasp: "pose(container).offset(0, 0, 0.055).rotate(x, 180 deg)"
  goal: "pose(pose(drop_box).position + (0, 0.05, 0.22), (180 deg, 0 deg, 0 deg))"
  lift: "start.offset_world(0, 0, approach)"
  above: "goal.offset_world(0, 0, approach)"
setup:
  - {move: "grasp.offset_world(0, 0, 0.12)", duration: 3 s}
  - {move: grasp, duration: 2 s}
  - gripper: close
demonstration:
  duration: duration
  path:
    - {through: [start, lift], share: 0.2}
    - {through: [lift, {between: [lift, above], bow: bow}, above], share: 0.55}
    - {through: [above, goal], share: 0.25}
  dwell: {time: "0.15 * duration", gripper: hold}
success:
  - lifted: container
  - {upright: container, within: 10 deg}
  - {reached: goal, within: 1.5 cm}
