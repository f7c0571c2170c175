name: wipe
description: "skill 3 of table wiping: the in-plane wiping stroke (force control adds the contact)"
encoder: rdmp
encoders:
  rdmp: {n_basis: 40}
