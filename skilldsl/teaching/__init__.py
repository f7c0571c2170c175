"""Simulated kinesthetic teaching: human-like demonstration motions and their recording on a robot."""

from skilldsl.teaching.motion import minimum_jerk, via_point_motion
from skilldsl.teaching.teacher import PLANNERS, TeacherStyle, plan_pick, plan_place, plan_pour, record

__all__ = ["PLANNERS", "TeacherStyle", "minimum_jerk", "plan_pick", "plan_place", "plan_pour", "record",
           "via_point_motion"]
