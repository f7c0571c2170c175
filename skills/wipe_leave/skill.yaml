name: wipe_leave
description: "skill 2 of table wiping: lift the wiper off the table"
encoder: rdmp
encoders:
  rdmp: {n_basis: 40}
