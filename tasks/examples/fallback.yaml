# fallback.yaml: the same task as fallback.task, in YAML (written by: skilldsl fmt fallback.task --to yaml)
task: fallback_example
markers:
  box: 2
skills:
  reach:
    path: skills/reach
    encoder: dmp
tree:
  sequence: memory
  children:
  - fallback: memory
    name: find the box
    children:
    - condition: marker_visible(box)
    - look:
      - box
    - sequence: memory
      children:
      - home: null
      - look:
        - box
  - fallback: reactive
    name: reach unless already there
    children:
    - condition: near(tcp(), pose(box).offset_world(0, 0, 0.1), 1 cm, 5 deg)
    - skill: reach
      goal: pose(box).offset_world(0, 0, 0.1)
