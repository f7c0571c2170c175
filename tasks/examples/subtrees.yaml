# subtrees.yaml: the same task as subtrees.task, in YAML (written by: skilldsl fmt subtrees.task --to yaml)
task: subtrees_example
include:
- library.task
subtrees:
  visit:
    params:
      m:
        type: marker
      height:
        type: number
        default: 0.1
    tree:
      sequence: memory
      name: visit
      children:
      - subtree: see
        m: m
      - skill: reach
        goal: pose(m).offset_world(0, 0, height)
tree:
  sequence: memory
  children:
  - subtree: visit
    m: box
  - subtree: visit
    m: drink
    height: 0.15
