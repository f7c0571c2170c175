# yaml-language-server: $schema=../../../../skilldsl/schema/scene.schema.json
# A fourth experiment: stack the red block on the blue one. Scored by the scorer of the `stacking` plugin
# (beside the task), which the task imports.
name: stack_blocks
objects:
  - {name: red, kind: block, size: [0.04, 0.04, 0.06], xy: [0.36, -0.12], mass: 0.05, graspable: true,
     color: [0.85, 0.2, 0.2, 1.0], marker_id: 5}
  - {name: blue, kind: block, size: [0.07, 0.07, 0.04], xy: [0.42, 0.10], mass: 0, color: [0.2, 0.3, 0.8, 1.0],
     marker_id: 6}
scorer: {kind: blocks_stacked, top: red, bottom: blue}
