"""Demonstrations from and to where people keep them: LeRobot datasets, robomimic HDF5 files, ROS 2 bags.

Each reader (:mod:`~skilldsl.datasets.lerobot`, :mod:`~skilldsl.datasets.robomimic`,
:mod:`~skilldsl.datasets.rosbag`) turns a source into :class:`~skilldsl.datasets.mapping.Episode` records -- the
source's own fields as arrays -- and a :class:`~skilldsl.datasets.mapping.Mapping` (which fields are the TCP
position, orientation and gripper, in which frame and units) turns each into a
:class:`~skilldsl.demos.Trajectory`. :mod:`~skilldsl.datasets.lerobot` also writes a skill's demonstrations as a
LeRobot dataset. The libraries they read with are the optional extra ``skilldsl[datasets]``
(:func:`~skilldsl.datasets.extra.require`). docs/datasets.md describes the formats and the mapping.
"""

FORMATS = ("lerobot", "robomimic", "rosbag")
#: position units of a source -> metres
UNITS = {"m": 1.0, "cm": 0.01, "mm": 0.001}
#: how a source writes orientations: quaternion component orders, or a rotation vector [rad]
ORIENTATION_FORMATS = ("xyzw", "wxyz", "rotvec")
