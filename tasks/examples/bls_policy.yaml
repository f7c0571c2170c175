# bls_policy.yaml: the same task as bls_policy.task, in YAML (written by: skilldsl fmt bls_policy.task --to yaml)
task: bls_policy_example
markers:
  box: 2
skills:
  reach:
    path: skills/reach
    encoder: dmp
policies:
  offsets:
    inputs:
    - force()
    - torque()
    outputs:
    - dx
    - dy
    hyperparameters:
      n_feature_groups: 4
      nodes_per_group: 5
      n_enhancement: 20
      ridge: 0.001
      seed: 0
tree:
  learn: offsets
  relabel: success_offset
  point: tcp().position
  child:
    retry: 5
    child:
      sequence: memory
      name: attempt
      children:
      - predict: offsets
      - skill: reach
        goal: pose(box).offset_world(bb.dx, bb.dy, 0.05)
      - condition: marker_visible(box)
