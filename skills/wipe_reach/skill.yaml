name: wipe_reach
description: "skill 1 of table wiping: over the parts to the start of a row (run with shape_scale (1, 2))"
encoder: rdmp
encoders:
  rdmp: {n_basis: 40}
# meant to touch: the wiper rests on the table and the person pushes the arm (no contact check)
contact: off
