"""Learners that map sensor readings to motion parameters online (the Broad Learning System).

Its hyperparameters are in :mod:`skilldsl.learning.params`, which loads without numpy; the names below
import the learner (numpy, scipy) on first use.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from skilldsl.learning.bls import BLSInputError, BroadLearningSystem, NotFittedError, load_bls

__all__ = ["BLSInputError", "BroadLearningSystem", "NotFittedError", "load_bls"]


def __getattr__(name: str):
    if name not in __all__:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    from skilldsl.learning import bls

    value = getattr(bls, name)
    globals()[name] = value
    return value
