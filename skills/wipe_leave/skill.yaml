name: wipe_leave
description: "skill 2 of table wiping: lift the wiper off the table"
encoder: rdmp
encoders:
  rdmp: {n_basis: 40}
# meant to touch: the wiper rests on the table and the person pushes the arm (no contact check)
contact: off
