"""Demonstrations: the Trajectory type, CSV IO and the preprocessing pipeline shared by all encoders."""

from skilldsl.demos.io import COLUMNS, load_demo, load_demos, save_demo
from skilldsl.demos.preprocess import (
    DEFAULT_DT,
    from_state,
    hemisphere_continuity,
    mean_quaternion,
    normalize,
    preprocess,
    resample,
    smooth,
    to_state,
)
from skilldsl.demos.trajectory import Trajectory

__all__ = [
    "COLUMNS",
    "DEFAULT_DT",
    "Trajectory",
    "from_state",
    "hemisphere_continuity",
    "load_demo",
    "load_demos",
    "mean_quaternion",
    "normalize",
    "preprocess",
    "resample",
    "save_demo",
    "smooth",
    "to_state",
]
