# sequence.yaml: the same task as sequence.task, in YAML (written by: skilldsl fmt sequence.task --to yaml)
task: sequence_example
markers:
  box: 2
skills:
  reach:
    path: skills/reach
    encoder: dmp
    params:
      duration: 2 s
tree:
  sequence: memory
  name: reach and come back
  children:
  - gripper: open
  - skill: reach
    goal: pose(box).offset_world(0, 0, 0.1)
  - wait: 0.5 s
  - gripper: close
  - home: null
    duration: 2 s
