# peg_ring.yaml: the same task as peg_ring.task, in YAML (written by: skilldsl fmt peg_ring.task --to yaml).
#
# Peg-in-ring assembly with force feedback: experiment B of the skill-transfer paper (its Figure 9 tree:
# a Sequence, two Fallbacks, a Parallel, two Conditions and five Actions; decorators are not counted: the
# guard's condition is the contact condition, watched at every tick while the insertion runs).
#
# A 38 mm peg on the wrist F/T sensor, a 40 mm ring on the table at a position known only to 1-5 mm. The peg
# starts above the prior estimate, tip 3 mm above the ring (the experimenter's start position). Each insertion
# descends while watching the force: a contact |f| > h1 stops it. Inserted if the peg got deep enough and the
# contact is the success wrench (|f - f_d| < h2; the force alone is not enough: a peg landing flat on the ring
# top, beyond the chamfer, reads nearly f_d too; nor is depth: a peg sent off the ring by a bad early prediction
# lands on the table, as deep as in the ring, so a success must also lie within search_radius of the
# estimate); otherwise the BLS predicts the offset to the ring centre from
# the contact, the peg retracts, realigns by that offset, approaches and tries again. After a success every
# prediction of the episode is relabelled with the offset from its insertion point to the success point and
# learnt incrementally (paper eqs. 17-20). Heights are TCP heights; the peg tip is 40 mm below the TCP.
#
# Beyond the paper's tree, the search is bounded (two `set` nodes keep its state on the blackboard): the BLS's
# corrections are clipped to the range of the offsets it learnt, every insertion stays within `region` of the
# estimate, and a search that diverges falls back to a spiral (see the parameters below, docs/assembly.md).
task: peg_ring
# its cell for `skilldsl run`: the peg on the arm, the ring on the table
import:
- skilldsl.assembly
params:
  # prior estimate of the ring centre on the table [m] (given per trial)
  estimate:
    type: vector
    default: (0.4, 0, 0)
  # an insertion this far from the estimate is not the ring (prior: 1-5 mm)
  search_radius:
    type: number
    default: 8 mm
  # peg tip 3 mm above the ring top (ring 15 mm high)
  approach_z:
    type: number
    default: 58 mm
  # peg tip 13 mm above the ring top
  retract_z:
    type: number
    default: 68 mm
  # peg tip 10 mm below the ring top: inserted
  inserted_z:
    type: number
    default: 45 mm
  # one insertion: to 1 mm below the table, so a success ends on the table
  insert_depth:
    type: number
    default: 19 mm
  insert_time:
    type: number
    default: 4 s
  # contact threshold on |f|
  h1:
    type: number
    default: 1 N
  # success threshold on |f - f_d|
  h2:
    type: number
    default: 1.5 N
  # force [N] of a successful insertion: the peg on the table inside the ring
  f_d:
    type: vector
    default: (0, 0.4, 3.6)
  max_attempts:
    type: number
    default: 30
  # The bounded search. Every insertion point stays within `region` of the estimate (where the ring can be: the
  # prior's 5 mm bound plus the 1 mm clearance). The search falls back from the BLS to a spiral around the best
  # point so far (that of the deepest contact: the contact height rises 1 mm per mm off the centre) when the BLS
  # diverges: `patience` contacts in a row no deeper than the best, or a correction longer than any contact can
  # justify (`max_step`: the chamfer's 6 mm plus the clearance). A deeper contact during the spiral re-centres it.
  region:
    type: number
    default: 6 mm
  patience:
    type: number
    default: 3
  max_step:
    type: number
    default: 7 mm
  # the spiral of the blind baseline: no 1.7 mm disk is missed
  spiral_pitch:
    type: number
    default: 1 mm
  spiral_step:
    type: number
    default: 0.9 mm
blackboard:
  # the BLS's correction (written by predict ring)
  dx:
    type: number
    default: 0
  dy:
    type: number
    default: 0
  # the insertion point of the deepest contact so far, and its depth
  best:
    type: vector
    default: estimate
  best_depth:
    type: number
    default: -1 m
  # the way the last deeper contact lay from the one before
  heading:
    type: vector
    default: (0, 0, 0)
  # contacts since the deepest one
  stale:
    type: number
    default: 0
  # 0: the BLS guides the search; k > 0: the k-th spiral point around best
  spiral:
    type: number
    default: 0
  # the next insertion point (z unused)
  target:
    type: vector
    default: estimate
skills:
  move:
    path: ../skills/peg_move
    encoder: rdmp
policies:
  # The BLS: contact wrench (torque in units of 0.1 N m) and how far the peg got down (in cm) -> offset to the
  # ring centre [m]. input_scaling none: the inputs are already of order 1 in these units.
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
      out_of_range: '"clip"'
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
          # the search's state: the deepest contact so far is the best estimate so far
          - set:
              stale: 0 if approach_z - tcp().z > bb.best_depth else bb.stale + 1
              heading: (tcp().x, tcp().y, 0) - bb.best if bb.stale == 0 else bb.heading
              best: (tcp().x, tcp().y, 0) if bb.stale == 0 else bb.best
              best_depth: max(approach_z - tcp().z, bb.best_depth)
          - parallel: all
            name: predict and retract
            children:
            - predict: ring
            - skill: move
              goal: tcp().offset_world(0, 0, retract_z - tcp().z)
              duration: 0.6 s
          # the next point: the BLS's, or once it diverged the spiral's; in the region either way
          - set:
              spiral: (1 if bb.stale == 0 else bb.spiral + 1) if bb.spiral > 0 else 1 if bb.stale >= patience or
                norm((bb.dx, bb.dy, 0)) > max_step else 0
              target: estimate + clip_norm(((tcp().x + bb.dx, tcp().y + bb.dy, 0) if bb.spiral == 0 else bb.best
                + spiral(bb.spiral, spiral_pitch, spiral_step, bb.heading)) - estimate, region)
          - skill: move
            goal: tcp().offset_world(bb.target.x - tcp().x, bb.target.y - tcp().y, 0)
            duration: 0.8 s
          - skill: move
            goal: tcp().offset_world(0, 0, approach_z - tcp().z)
            duration: 0.6 s
