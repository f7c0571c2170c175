"""Learners that map sensor readings to motion parameters online (the Broad Learning System).

Its hyperparameters are in :mod:`skilldsl.learning.params`, which loads without numpy; the names below
import the learner (numpy, scipy) on first use.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from skilldsl.lazy import lazy_attributes

if TYPE_CHECKING:
    from skilldsl.learning.bls import BLSInputError, BroadLearningSystem, NotFittedError, OutOfRangeError, load_bls

__all__ = ["BLSInputError", "BroadLearningSystem", "NotFittedError", "OutOfRangeError", "load_bls"]


__getattr__ = lazy_attributes(__name__, dict.fromkeys(__all__, "skilldsl.learning.bls"))
