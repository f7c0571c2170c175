# library.yaml: the same task as library.task, in YAML (written by: skilldsl fmt library.task --to yaml)
markers:
  box: 2
  drink: 1
skills:
  reach:
    path: skills/reach
    encoder: dmp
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
