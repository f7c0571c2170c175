# expressions.yaml: the same task as expressions.task, in YAML (written by: skilldsl fmt expressions.task --to yaml)
task: expressions_example
params:
  target:
    type: marker
    default: box
  lift:
    type: number
    default: 10 cm
  approach:
    type: vector
    default: (0, 0, -0.05)
  yaw:
    type: number
    default: -120 deg
  park:
    type: pose
    default: pose((0.3, 0.0, 0.3), (180 deg, 0, 0))
  fast:
    type: bool
    default: true
  note:
    type: string
    default: '"goals follow the tag"'
markers:
  box: 2
skills:
  reach:
    path: skills/reach
    encoder: dmp
    hyperparameters:
      n_basis: 30
    params:
      duration: 2 s
tree:
  sequence: memory
  children:
  - skill: reach
    goal: pose(target).offset(0.2, 0.08, -0.06)
  - skill: reach
    goal: pose(target).offset(approach * 2).offset_world(0, 0, lift)
  - skill: reach
    goal: pose(target).offset(0, 0.02, 0).rotate(z, yaw)
  - skill: reach
    goal: pose(target).rotate_world((0, 0, 1), 45 deg)
    duration: 3 s
  - skill: reach
    goal: pose(pose(target).position + (0, 0, lift))
  - skill: reach
    goal: park
    start: tcp()
  - condition: fast and distance(tcp(), park) < 0.5 * 2 m
  - set: note
    value: note
