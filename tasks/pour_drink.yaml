# pour_drink.yaml: the same task as pour_drink.task, in YAML (written by: skilldsl fmt pour_drink.task --to yaml)
task: pour_drink
params:
  container:
    type: marker
    default: drink
  drop_box:
    type: marker
    default: box
  align_offset:
    type: vector
    default: (0.2, 0.08, -0.06)
  pour_shift:
    type: number
    default: 0.02
  pour_angle:
    type: number
    default: -120 deg
markers:
  drink: 1
  box: 2
  glass: 3
skills:
  pick:
    path: ../skills/pick
    encoder: gmr
  place:
    path: ../skills/place
    encoder: gmr
  pour:
    path: ../skills/pour
    encoder: gmr
tree:
  sequence: memory
  name: POUR_DRINK
  children:
  - skill: pick
    goal: pose(container)
  - skill: place
    goal: pose(drop_box).offset(align_offset)
  - skill: pour
    goal: pose(drop_box).offset(0, pour_shift, 0).rotate(z, pour_angle)
