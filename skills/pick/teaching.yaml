# How the virtual teacher demonstrates PICK (docs/teaching.md): `skilldsl demos generate pick`.
# From around the home pose (the observation pose) to the grasp: the TCP on the container's axis 5.5 cm above
# its bottom, pointing down, fingers closing across the container's y axis (away from the tag tab on its -x
# side); the gripper closes at the end. Lengths in metres where they are the study's numbers, so that the
# committed demonstrations are what this file makes.
skill: pick
scene: random          # a new random POUR_DRINK scene for every attempt
count: 9               # the comparative study's PICK demonstrations
stream: 0
vary:                  # one person's style, drawn for every attempt in this order
  duration: {uniform: [8 s, 16 s]}
  approach: {uniform: [0.07 m, 0.14 m]}     # height above the grasp where the descent starts
  bow: {normal: [0 m, 0.03 m]}              # sideways bow of the transfer
wobble: {position: 0.4 mm, angle: 0.25 deg}
params:
  goal: "pose(container).offset(0, 0, 0.055).rotate(x, 180 deg)"
  above: "goal.offset_world(0, 0, approach)"
setup:
  # the start: around the home pose, up to 5 cm / 5 cm / 4 cm away and turned up to 20 deg about the vertical
  - {move: home, duration: 2 s, spread: {position: [0.05 m, 0.05 m, 0.04 m], yaw: 20 deg}}
demonstration:
  duration: duration
  path:
    - {through: [start, {between: [start, above], bow: bow}, above], share: 0.7}
    - {through: [above, goal], share: 0.3}
  dwell: {time: "0.15 * duration", gripper: close}
after:
  - {move: "tcp().offset_world(0, 0, 0.05)", duration: 1.5 s}    # does it hold?
success:
  - lifted: container
