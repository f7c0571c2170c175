# yaml-language-server: $schema=../../../skilldsl/schema/scene.schema.json
# The scene of the examples (docs/scenes.md): `skilldsl run tasks/examples/X.task --robot kinematic` uses it
# because it is scenes/default.yaml beside the task; pass --scene FILE to use another.
# A cup with the drink tag (1) and the receiving box (tag 2), both in reach of the example skill.
name: examples
objects:
- {name: drink, kind: cup, xy: [0.35, -0.15], marker_id: 1}
- {name: box, kind: box, xy: [0.50, 0.10], marker_id: 2}
