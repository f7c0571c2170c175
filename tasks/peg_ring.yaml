# peg_ring.yaml: the same task as peg_ring.task, in YAML (written by: skilldsl fmt peg_ring.task --to yaml);
# see peg_ring.task for the commented version.
task: peg_ring
import:
- skilldsl.assembly
params:
  estimate:
    type: vector
    default: (0.4, 0, 0)
  search_radius:
    type: number
    default: 8 mm
  approach_z:
    type: number
    default: 58 mm
  retract_z:
    type: number
    default: 68 mm
  inserted_z:
    type: number
    default: 45 mm
  insert_depth:
    type: number
    default: 19 mm
  insert_time:
    type: number
    default: 4 s
  h1:
    type: number
    default: 1 N
  h2:
    type: number
    default: 1.5 N
  f_d:
    type: vector
    default: (0, 0.4, 3.6)
  max_attempts:
    type: number
    default: 30
skills:
  move:
    path: ../skills/peg_move
    encoder: rdmp
policies:
  ring:
    inputs:
    - force()
    - torque() / 0.1
    - (approach_z - tcp().z) / 1 cm
    outputs:
    - dx
    - dy
    hyperparameters:
      n_feature_groups: 6
      nodes_per_group: 8
      n_enhancement: 60
      ridge: 0.0001
      input_scaling: '"none"'
      seed: 0
    data: peg_ring_init.csv
tree:
  learn: ring
  relabel: success_offset
  point: tcp().position
  child:
    retry: max_attempts
    child:
      fallback: memory
      name: inserted, else correct
      children:
      - fallback: memory
        name: insert
        children:
        - guard: not force_above(h1)
          child:
            skill: move
            goal: tcp().offset_world(0, 0, -insert_depth)
            duration: insert_time
        - condition: tcp().z < inserted_z and norm(force() - f_d) < h2 and distance(tcp().position, (estimate.x,
            estimate.y, tcp().z)) < search_radius
      - force_failure:
          sequence: memory
          name: correct
          children:
          - parallel: all
            name: predict and retract
            children:
            - predict: ring
            - skill: move
              goal: tcp().offset_world(0, 0, retract_z - tcp().z)
              duration: 0.6 s
          - skill: move
            goal: tcp().offset_world(bb.dx, bb.dy, 0)
            duration: 0.8 s
          - skill: move
            goal: tcp().offset_world(0, 0, approach_z - tcp().z)
            duration: 0.6 s
