# parallel.yaml: the same task as parallel.task, in YAML (written by: skilldsl fmt parallel.task --to yaml)
task: parallel_example
markers:
  box: 2
skills:
  reach:
    path: skills/reach
    encoder: dmp
tree:
  sequence: memory
  children:
  - set: attempts
    value: 0
  - parallel: one
    name: reach, but give up after 10 s
    children:
    - skill: reach
      goal: pose(box).offset_world(0, 0, 0.1)
    - sequence: memory
      children:
      - wait: 10 s
      - condition: false
  - parallel: all
    name: look while waiting
    children:
    - look:
      - box
    - wait: 0.2 s
  - parallel: threshold
    success: 2
    failure: 2
    name: two of three
    children:
    - condition: marker_visible(box)
    - condition: bb.attempts < 3
    - look: null
