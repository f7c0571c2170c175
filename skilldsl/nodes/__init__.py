"""The leaves (and the few composites/decorators py_trees lacks) that skilldsl trees are made of.

All are :class:`py_trees.behaviour.Behaviour` subclasses that receive the run's
:class:`~skilldsl.nodes.context.RunContext` through ``setup(context=...)``.
"""

from skilldsl.nodes.base import Leaf
from skilldsl.nodes.conditions import (
    COMPARISONS,
    BlackboardCompare,
    Condition,
    ExpressionCondition,
    ForceAbove,
    Holding,
    MarkerVisible,
    Near,
)
from skilldsl.nodes.context import (
    BlackboardKeyMissing,
    Environment,
    LazyValue,
    MarkerNotVisible,
    RunContext,
    Value,
    constant,
)
from skilldsl.nodes.decorators import RobotClockDelay, RobotClockTimeout
from skilldsl.nodes.entries import BlackboardScope, EntryTypeError, InputPort, OutputPort
from skilldsl.nodes.hooks import Hooked, TraceStatus
from skilldsl.nodes.observation import LookFrom
from skilldsl.nodes.parallel import SuccessOnAll, SuccessOnOne, SuccessOnThreshold, ThresholdParallel
from skilldsl.nodes.primitives import (
    Gripper,
    Look,
    MotionLeaf,
    MoveHome,
    SetBlackboard,
    UserAction,
    Wait,
    action_from_function,
    min_jerk_line,
)
from skilldsl.nodes.skill_action import SkillAction, SkillBinding
from skilldsl.nodes.switch import Switch

__all__ = [
    "COMPARISONS",
    "BlackboardCompare",
    "BlackboardKeyMissing",
    "BlackboardScope",
    "Condition",
    "EntryTypeError",
    "Environment",
    "ExpressionCondition",
    "ForceAbove",
    "Gripper",
    "Holding",
    "Hooked",
    "InputPort",
    "LazyValue",
    "Leaf",
    "Look",
    "LookFrom",
    "MarkerNotVisible",
    "MarkerVisible",
    "MotionLeaf",
    "MoveHome",
    "OutputPort",
    "Near",
    "RobotClockDelay",
    "RobotClockTimeout",
    "RunContext",
    "SetBlackboard",
    "SkillAction",
    "SkillBinding",
    "SuccessOnAll",
    "SuccessOnOne",
    "SuccessOnThreshold",
    "Switch",
    "ThresholdParallel",
    "TraceStatus",
    "UserAction",
    "Value",
    "Wait",
    "action_from_function",
    "constant",
    "min_jerk_line",
]
