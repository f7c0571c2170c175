# The example plugin's scene (docs/scenes.md): a cup with tag 3, in reach of the arm.
name: example_plugin
objects:
- {name: cup, kind: cup, xy: [0.45, 0.10], marker_id: 3}
