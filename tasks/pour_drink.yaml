# pour_drink.yaml: the same task as pour_drink.task, in YAML (written by: skilldsl fmt pour_drink.task --to yaml).
# POUR_DRINK, Algorithm 1 of the comparative study: PICK(container) -> PLACE_TO_ALIGN(drop_box) -> POUR(drop_box).
# See pour_drink.task for the frames of the tags and the TCP behind the offsets, and why PICK uses DMP.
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
  box_centre:
    type: vector
    default: (0, 0.102, -0.0605)
  align_above:
    type: vector
    default: (0, 0.05, 0.22)
  down:
    type: vector
    default: (180 deg, 0 deg, 0 deg)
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
    encoder: dmp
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
    goal: pose(pose(drop_box).offset(box_centre).offset_world(align_above).position, down)
  - skill: pour
    goal: pose(pose(drop_box).offset(box_centre).offset_world(align_above).position, down).rotate_world(x, pour_angle)
