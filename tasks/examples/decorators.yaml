# decorators.yaml: the same task as decorators.task, in YAML (written by: skilldsl fmt decorators.task --to yaml)
task: decorators_example
params:
  attempts:
    type: number
    default: 3
markers:
  box: 2
skills:
  reach:
    path: skills/reach
    encoder: dmp
tree:
  sequence: memory
  children:
  - retry: attempts
    child:
      look:
      - box
  - guard: marker_visible(box)
    child:
      timeout: 8 s
      child:
        skill: reach
        goal: pose(box).offset_world(0, 0, 0.1)
  - repeat: 2
    child:
      sequence: memory
      children:
      - gripper: close
      - gripper: open
  - invert:
      condition: holding()
  - force_success:
      condition: force_above(15)
  - invert:
      force_failure:
        wait: 0 s
