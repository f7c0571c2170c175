name: wipe
description: "skill 3 of table wiping: the in-plane wiping stroke (force control adds the contact)"
encoder: rdmp
encoders:
  rdmp: {n_basis: 40}
# meant to touch: the wiper rests on the table and the person pushes the arm (no contact check)
contact: off
