"""Motion encoders: one module each, one registry.

>>> from skilldsl.encoders import available_encoders
>>> available_encoders()
['dmp', 'rdmp', 'gmr', 'tpgmm', 'gcbc']

What each encoder accepts is in :mod:`skilldsl.encoders.params`, which loads without numpy; this package
imports its numerical modules (and numpy) on first use of one of the names below, and an encoder's module
when its class is first asked for.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from skilldsl.lazy import lazy_attributes

if TYPE_CHECKING:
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


__getattr__ = lazy_attributes(__name__, dict.fromkeys(__all__, "skilldsl.encoders.base"))
