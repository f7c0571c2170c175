# Table wiping (the skill-transfer paper's first experiment); the same task as wipe_table.task (see there and
# docs/wiping.md).
task: wipe_table
import:
- skilldsl.wiping
params:
  start:
    type: vector
    default: (0.32, -0.08, 0)
  end:
    type: vector
    default: (0.52, -0.08, 0)
  rows:
    type: number
    default: 3
  spacing:
    type: number
    default: 8 cm
  force:
    type: number
    default: 10 N
  tolerance:
    type: number
    default: 2 cm
  height:
    type: number
    default: 2
  passes:
    type: number
    default: 4
  recoveries:
    type: number
    default: 6
  reach_time:
    type: number
    default: 1
skills:
  wipe_reach:
    path: ../skills/wipe_reach
    encoder: rdmp
  wipe_leave:
    path: ../skills/wipe_leave
    encoder: rdmp
tree:
  retry: passes
  child:
    sequence: memory
    name: pass
    children:
    - action: wipe_plan
      start: start
      end: end
      rows: rows
      spacing: spacing
    - repeat: rows
      child:
        sequence: memory
        name: row
        children:
        - skill: wipe_reach
          goal: bb.wipe_resume
          shape_scale:
          - 1
          - height
          temporal_scale: reach_time
        - retry: recoveries
          child:
            fallback: memory
            name: wipe, or return to the track and continue
            children:
            - action: wipe_row
              force: force
              tolerance: tolerance
            - sequence: memory
              name: recover
              children:
              - condition: off_track()
              - skill: wipe_reach
                goal: bb.wipe_resume
                shape_scale:
                - 1
                - height
                temporal_scale: reach_time
              - action: wipe_row
                force: force
                tolerance: tolerance
        - skill: wipe_leave
          goal: bb.wipe_leave
    - skill: wipe_leave
      goal: bb.wipe_lookout
      duration: 4 s
    - condition: table_clear()
