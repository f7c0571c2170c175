# yaml-language-server: $schema=../../skilldsl/schema/scene.schema.json
# POUR_DRINK, the comparative study's scenario 4 (container far at +y, box near at -y, both turned):
# a cup with 24 particles (tag 1), the receiving box (tag 2) and four table spots (tags 10-13).
# The format: docs/scenes.md.
name: scenario4
objects:
- name: container
  kind: cup
  xy: [0.46, 0.14]
  yaw_deg: 20.0
  marker_id: 1
  particles: 24
- name: drop_box
  kind: box
  xy: [0.32, -0.18]
  yaw_deg: -20.0
  marker_id: 2
  particles: 0
spots:
- name: spot0
  xy: [0.25, 0.33]
  marker_id: 10
  yaw_deg: 0.0
- name: spot1
  xy: [0.25, -0.33]
  marker_id: 11
  yaw_deg: 0.0
- name: spot2
  xy: [0.55, 0.33]
  marker_id: 12
  yaw_deg: 0.0
- name: spot3
  xy: [0.55, -0.33]
  marker_id: 13
  yaw_deg: 0.0
marker_size_m: 0.03
