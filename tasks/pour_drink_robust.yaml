# pour_drink_robust.yaml: the same task as pour_drink_robust.task, in YAML (written by: skilldsl fmt pour_drink_robust.task --to yaml)
task: pour_drink_robust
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
    encoder: gmr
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
      - retry: 2
        child:
          look:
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
          - subtree: see
            m: obj
          - gripper: open
          - skill: pick
            goal: pose(obj)
          - condition: holding()
  align:
    params:
      target:
        type: marker
      offset:
        type: vector
    tree:
      fallback: memory
      name: aligned
      children:
      - condition: near(tcp(), pose(target).offset(offset), 1.5 cm, 10 deg)
      - sequence: memory
        name: align
        children:
        - subtree: see
          m: target
        - skill: place
          goal: pose(target).offset(offset)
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
      offset: align_offset
    - condition: holding()
    - subtree: align
      target: drop_box
      offset: align_offset
    - guard: holding()
      child:
        skill: pour
        goal: pose(drop_box).offset(0, pour_shift, 0).rotate(z, pour_angle)
