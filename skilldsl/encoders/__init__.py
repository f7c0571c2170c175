"""Motion encoders: one module each, one registry.

>>> from skilldsl.encoders import available_encoders
>>> available_encoders()
['dmp', 'rdmp', 'gmr', 'tpgmm', 'gcbc']
"""

from skilldsl.encoders.base import (
    FORMAT_VERSION,
    Encoder,
    NotFittedError,
    Rollout,
    available_encoders,
    encoder_class,
    load_encoder,
    make_encoder,
    register_encoder,
)

__all__ = [
    "FORMAT_VERSION",
    "Encoder",
    "NotFittedError",
    "Rollout",
    "available_encoders",
    "encoder_class",
    "load_encoder",
    "make_encoder",
    "register_encoder",
]
from skilldsl.encoders import dmp, rdmp  # noqa: F401, E402, I001
from skilldsl.encoders import gcbc  # noqa: F401, E402, I001
from skilldsl.encoders import gmr, tpgmm  # noqa: F401, E402, I001
