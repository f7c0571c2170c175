# yaml-language-server: $schema=../../skilldsl/schema/scene.schema.json
# Peg-in-ring assembly (experiment B of the skill-transfer paper), the cell of tasks/peg_ring.task's default
# estimate: the ring (a 40 mm hole) on the table at (0.40, 0), the 38 mm chamfered peg on the flange, its tip
# 3 mm above the ring top straight above the estimate. python -m skilldsl.assembly.scene writes it; the
# format: docs/scenes.md.
name: peg_ring
objects:
  - {name: ring, kind: ring, xy: [0.40, 0.0], radius: 0.020, outer_radius: 0.034, height: 0.015}
start:                      # the peg tip 3 mm above the ring top (the IK from the robot file's peg_ring posture)
  position: [0.40, 0.0, 0.058]
  quaternion: [1.0, 0.0, 0.0, 0.0]
  ik_seed: peg_ring
  settle_s: 0.2             # at rest with the peg mounted, before the clock starts
tool:                       # the peg; the F/T sensor zeroed once it is mounted
  name: peg
  kind: peg
  radius: 0.019
  length: 0.070
  chamfer: 0.006
  mount: -0.030              # its top face; its tip 4 cm beyond the TCP
  mass: 0.05
  friction: 0.3
  weld: {max_force: 100000.0, erp: 1.0}
  tare: true
physics: {solver_iterations: 150, joint_iterations: 1}   # fewer iterations leave the welded peg millimetres of
#                        give under contact; more joint passes make the arm stiffer than the search was tuned on
scorer: {kind: peg_in_ring, ring: ring}
