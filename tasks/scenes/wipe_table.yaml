# yaml-language-server: $schema=../../skilldsl/schema/scene.schema.json
# Table wiping (the skill-transfer paper's first experiment), the cell of tasks/wipe_table.task's default plan
# (three rows 8 cm apart from (0.32, -0.08) to (0.52, -0.08)): the wiper on the flange, 12 red cubes scattered
# over the band the rows sweep (from the run's seed), the green target zone beyond the end line.
# python -m skilldsl.wiping.scene writes it from the plan; the format: docs/scenes.md.
name: wipe_table
start:                      # the tool pointing down 19 cm over the table (the robot file's wiping posture)
  position: [0.3133, 0.0, 0.1942]
  quaternion: [1.0, 0.0, 0.0, 0.0]
  posture: wiping
tool:                       # a 12 cm bar with a soft pad (10 N at 3 mm)
  name: wiper
  kind: block
  size: [0.03, 0.12, 0.025]
  mount: 0.01                # its pad face 3.5 cm beyond the TCP
  mass: 0.1
  friction: 0.3
  color: [0.2, 0.6, 0.9, 1.0]
  contact: {stiffness: 3000.0, damping: 150.0}
  weld: {max_force: 2000.0}
patches:
  - {name: zone, xy: [0.58, 0.0], size: [0.12, 0.32], color: [0.35, 0.75, 0.35, 1.0]}
scatter:
  - name: part
    count: 12
    size: 0.02
    min_gap: 0.03
    mass: 0.01
    friction: 0.4
    spinning_friction: 0.001
    color: [0.9, 0.08, 0.08, 1.0]
    region: {start: [0.32, -0.08], end: [0.52, -0.08], along: [0.06, 0.15], across: [-0.03, 0.19]}
physics: {solver_iterations: 10, joint_iterations: 1}   # what the force loop was tuned on
settle_s: 0.2               # the cubes come to rest
scorer: {kind: parts_in_zone, parts: part, end: [0.52, -0.08], direction: [1.0, 0.0]}
