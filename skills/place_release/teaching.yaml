# How the virtual teacher demonstrates PLACE_RELEASE (the study's PLACE, Table V; docs/teaching.md):
# `skilldsl demos generate place_release`. Holding the container from the grasp, lift it, carry it to the
# spot on the table 20 cm beside the box (along the base y axis, on the side towards y = 0, so that the spot
# stays on the reachable table wherever the box is), lower it until its bottom is 5 mm above the table and
# let go; judged by the PLACE rule (the container stands, released, within 1.5 cm / 10 deg of where the grasp
# puts it with the TCP at the goal).
skill: place_release
scene: random
count: 5
stream: 3
vary:
  duration: {uniform: [8 s, 16 s]}
  approach: {uniform: [0.07 m, 0.14 m]}
  bow: {normal: [0 m, 0.03 m]}
wobble: {position: 0.4 mm, angle: 0.25 deg}
params:
  grasp: "pose(container).offset(0, 0, 0.055).rotate(x, 180 deg)"
  box: "pose(drop_box).position"
  goal: "pose(box + (0, -0.2 if box.y > 0 else 0.2, 0.055 + 0.005), (180 deg, 0 deg, 0 deg))"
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
  dwell: {time: "0.15 * duration", gripper: open}
after:
  - wait: 0.5 s          # let the released container settle
success:
  - {placed: container, at: goal}
