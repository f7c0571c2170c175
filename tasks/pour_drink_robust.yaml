# pour_drink_robust.yaml: the same task as pour_drink_robust.task, in YAML (written by: skilldsl fmt pour_drink_robust.task --to yaml)
task: pour_drink_robust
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
  attempts:
    type: number
    default: 3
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
subtrees:
  see:
    params:
      m:
        type: marker
    tree:
      fallback: memory
      name: see
      children:
      - condition: marker_visible(m)
      - retry: 3
        child:
          sequence: memory
          name: look again
          children:
          - wait: 1 s
          - look:
            - m
      - sequence: memory
        name: look from home
        children:
        - home: null
        - look:
          - m
  grasp:
    params:
      obj:
        type: marker
      tries:
        type: number
        default: 3
    tree:
      fallback: memory
      name: hold
      children:
      - condition: holding()
      - retry: tries
        child:
          sequence: memory
          name: grasp
          children:
          - gripper: open
          - home: null
          - subtree: see
            m: obj
          - skill: pick
            goal: pose(obj).offset(grasp_offset).rotate(z, 90 deg).rotate(x, 180 deg)
          - condition: holding()
  align:
    params:
      target:
        type: marker
    tree:
      fallback: memory
      name: aligned
      children:
      - condition: near(tcp(), pose(pose(target).offset(box_centre).offset_world(align_above).position, down), 1.5
          cm, 10 deg)
      - skill: place
        goal: pose(pose(target).offset(box_centre).offset_world(align_above).position, down)
tree:
  retry: attempts
  child:
    sequence: memory
    name: POUR_DRINK robust
    children:
    - subtree: grasp
      obj: container
    - subtree: align
      target: drop_box
    - condition: holding()
    - subtree: align
      target: drop_box
    - guard: holding()
      child:
        skill: pour
        goal: pose(pose(drop_box).offset(box_centre).offset_world(align_above).position, down).rotate_world(x, pour_angle)
