name: wipe_reach
description: "skill 1 of table wiping: over the parts to the start of a row (run with shape_scale (1, 2))"
encoder: rdmp
encoders:
  rdmp: {n_basis: 40}
