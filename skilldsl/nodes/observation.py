"""``look_from(pose)``: a second observation pose, for tags out of view from the first.

The TCP moves to ``pose`` along a straight minimum-jerk line with the gripper as it is (a held container stays
held: the fingers stay commanded closed), then perception runs there: every marker seen is remembered, so that
the goals evaluated afterwards use them (a tag that PLACE lost from the first pose, at the edge of the table).
"""

from __future__ import annotations

from skilldsl.geometry import Pose
from skilldsl.nodes.context import Value
from skilldsl.nodes.primitives import MotionLeaf, min_jerk_line


class LookFrom(MotionLeaf):
    """Move the TCP to the pose ``pose`` evaluates to, then look; SUCCESS once there (whatever is seen)."""

    def __init__(self, name: str, pose: Value, source: str | None = None):
        super().__init__(name, source)
        self.pose = pose

    def start_motion(self, env) -> None:
        goal = self.pose(env)
        if not isinstance(goal, Pose):
            raise TypeError(f"look_from needs a pose, got {type(goal).__name__}")
        robot = self.robot
        # holding: keep the fingers commanded closed, as a skill carrying the object does (the opening measured
        # now, commanded for the whole motion, lets go when the grip settles a little tighter on the way)
        gripper = 0.0 if robot.holding() else robot.gripper_opening()
        self.trajectory = min_jerk_line(robot.tcp_pose(), goal, None, robot.control_period, gripper)
        robot.execute(self.trajectory)

    def success_message(self) -> str:
        seen = self.context.look()
        names = ", ".join(sorted(self.context.marker_name(m) for m in seen))
        return f"seen from there: {names}" if names else "no marker seen from there"
