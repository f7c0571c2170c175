"""The optional libraries of the dataset formats: a missing one is a clear message naming the extra."""

from __future__ import annotations

import importlib

from skilldsl.errors import UserError

#: module -> what needs it
NEEDED_BY = {"pyarrow": "LeRobot datasets", "h5py": "robomimic HDF5 files", "rosbags": "ROS 2 bags"}


def require(module: str):
    """The imported ``module``, or a :class:`UserError` saying to ``pip install 'skilldsl[datasets]'``."""
    try:
        return importlib.import_module(module)
    except ImportError:
        raise UserError(f"{NEEDED_BY.get(module.split('.')[0], 'this format')} need the {module.split('.')[0]} "
                        "package: pip install 'skilldsl[datasets]'") from None
