"""Simulated kinesthetic teaching: human-like demonstration motions, teaching files, teaching by hand.

The package's names are imported on first use (:mod:`skilldsl.lazy`), so that knowing whether a file is a
teaching file (:func:`is_teaching_file`, which ``skilldsl check`` asks) costs nothing.
"""

from pathlib import Path

from skilldsl.lazy import lazy_attributes

TEACHING_FILE = "teaching.yaml"
_HOMES = {"minimum_jerk": "skilldsl.teaching.motion", "via_point_motion": "skilldsl.teaching.motion",
          **dict.fromkeys(("PLANNERS", "TeacherStyle", "plan_pick", "plan_place", "plan_pour", "record"),
                          "skilldsl.teaching.teacher")}
__all__ = ["PLANNERS", "TEACHING_FILE", "TeacherStyle", "is_teaching_file", "minimum_jerk", "plan_pick", "plan_place",
           "plan_pour", "record", "via_point_motion"]
__getattr__ = lazy_attributes(__name__, _HOMES)


def is_teaching_file(path) -> bool:
    """Whether ``path`` names a teaching file: ``teaching.yaml`` or ``*.teaching.yaml``."""
    name = Path(path).name
    return name == TEACHING_FILE or name.endswith("." + TEACHING_FILE)
