# pour_drink.yaml: the same task as pour_drink.task, in YAML (written by: skilldsl fmt pour_drink.task --to yaml).
# POUR_DRINK, Algorithm 1 of the comparative study: PICK(container) -> PLACE_TO_ALIGN(drop_box) -> POUR(drop_box).
# Offsets are in the tags' own axes [m]; see pour_drink.task for the frames of the tags and the TCP.
task: pour_drink
params:
  container:
    type: marker
    default: drink
  drop_box:
    type: marker
    default: box
  grasp_offset:
    type: vector
    default: (0, 0.053, -0.0355)
  align_offset:
    type: vector
    default: (-0.05, 0.102, 0.1595)
  pour_angle:
    type: number
    default: 115 deg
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
    goal: pose(container).offset(grasp_offset).rotate(z, 90 deg).rotate(x, 180 deg)
  - skill: place
    goal: pose(drop_box).offset(align_offset).rotate(z, 90 deg).rotate(x, 180 deg)
  - skill: pour
    goal: pose(drop_box).offset(align_offset).rotate(z, 90 deg).rotate(x, 180 deg).rotate(x, pour_angle)
