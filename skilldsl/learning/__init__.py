"""Learners that map sensor readings to motion parameters online (the Broad Learning System)."""

from skilldsl.learning.bls import BLSInputError, BroadLearningSystem, NotFittedError, load_bls

__all__ = ["BLSInputError", "BroadLearningSystem", "NotFittedError", "load_bls"]
