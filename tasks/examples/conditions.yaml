# conditions.yaml: the same task as conditions.task, in YAML (written by: skilldsl fmt conditions.task --to yaml)
task: conditions_example
markers:
  box: 2
tree:
  sequence: memory
  children:
  - set: tries
    value: 0
  - look: null
  - fallback: memory
    children:
    - condition: marker_visible(box) and not holding()
    - condition: holding()
  - condition: not force_above(30)
  - condition: near(tcp(), tcp(), 1 mm, 0.5 deg)
  - set: tries
    value: bb.tries + 1
  - condition: bb.tries == 1 and bb.tries >= 1
