"""Primitive action leaves: gripper, move home, wait, look, set a blackboard variable, user actions.

Motions (gripper, move home) are RUNNING while the robot reports its motion RUNNING, SUCCESS when it
succeeded and FAILURE when it failed or was refused; halting one (``terminate(INVALID)``) stops the robot.
Waiting uses the robot's clock, never wall time.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

import numpy as np
import py_trees
from scipy.spatial.transform import Rotation

from skilldsl.demos import Trajectory
from skilldsl.errors import UserError
from skilldsl.geometry import Pose
from skilldsl.nodes.base import Leaf
from skilldsl.nodes.conditions import located
from skilldsl.nodes.context import BlackboardKeyMissing, MarkerNotVisible, NotInView, Value
from skilldsl.nodes.entries import InputPort, OutputPort, check_entry
from skilldsl.robot.base import MotionRefused, MotionStatus

Status = py_trees.common.Status

#: speed limits of generated straight-line motions (peak TCP speed [m/s], peak angular speed [rad/s])
MAX_SPEED, MAX_ANGULAR_SPEED, MIN_DURATION = 0.25, np.radians(90.0), 0.5


def min_jerk_line(start: Pose, goal: Pose, duration: float | None = None, dt: float = 0.02,
                  gripper: float = 1.0) -> Trajectory:
    """Straight line from ``start`` to ``goal`` with a minimum-jerk time law (SLERP for orientation).

    ``duration`` [s] defaults to the shortest one that keeps the peak speeds under :data:`MAX_SPEED` and
    :data:`MAX_ANGULAR_SPEED` (the min-jerk peak speed is 1.875 times the mean), at least
    :data:`MIN_DURATION`.
    """
    delta = start.rotation.inv() * goal.rotation
    if duration is None:
        distance = float(np.linalg.norm(goal.position - start.position))
        angle = float(np.linalg.norm(delta.as_rotvec()))
        duration = max(MIN_DURATION, 1.875 * distance / MAX_SPEED, 1.875 * angle / MAX_ANGULAR_SPEED)
    steps = max(1, int(np.ceil(duration / dt - 1e-9)))
    t = np.linspace(0.0, steps * dt, steps + 1)
    s = t / t[-1]
    s = 10 * s**3 - 15 * s**4 + 6 * s**5
    position = start.position + s[:, None] * (goal.position - start.position)
    quaternion = (start.rotation * Rotation.from_rotvec(s[:, None] * delta.as_rotvec())).as_quat()
    return Trajectory(t, position, quaternion, np.full(t.shape, float(gripper)))


class MotionLeaf(Leaf):
    """Base of leaves that start one robot motion in ``initialise`` and follow it in ``update``.

    A subclass starts its motion in ``start_motion`` and keeps the trajectory it sent in ``trajectory`` (None
    for a gripper command); the run's contact percept (:mod:`skilldsl.perception.contact`) starts anew with
    every motion. ``while_moving`` and ``on_arrival`` may fail the motion with a reason.
    """

    #: the motion is the fingers' (a grasp or a release): the wrist load changes by design
    moves_fingers = False
    trajectory: Trajectory | None = None

    def initialise(self) -> None:
        self.feedback_message = ""
        self._error: str | None = None
        self._started = False
        try:
            self.start_motion(self.context.environment())
            self._started = True
            self.context.contact().start(self.trajectory, gripper_moves=self.moves_fingers)
        except MotionRefused as refused:
            reason = str(refused)
            self._error = reason if reason.startswith("refused") else f"motion refused: {reason}"
        except (MarkerNotVisible, BlackboardKeyMissing, NotInView) as missing:
            self._error = str(missing)
        except UserError as error:  # bad value at run time: wrong type, unknown per-call parameter
            self._error = error.message

    def start_motion(self, env) -> None:
        raise NotImplementedError

    def success_message(self) -> str:
        return "done"

    def while_moving(self) -> str | None:
        """Why to stop the running motion now (it then fails), or None to go on."""
        return None

    def on_arrival(self) -> str | None:
        """Why a motion the robot finished is a failure after all, or None."""
        return None

    def update(self) -> Status:
        if self._error is not None:
            return self.fail(self._error)
        state = self.robot.motion()
        if state.status is MotionStatus.RUNNING:
            problem = self.while_moving()
            if problem is None:
                return Status.RUNNING
            self.robot.stop()
            self._started = False
            return self.fail(problem)
        if state.status is MotionStatus.SUCCEEDED:
            problem = self.on_arrival()
            if problem is not None:
                return self.fail(problem)
            self.context.contact().arrived()
            self.feedback_message = self.success_message()
            return Status.SUCCESS
        return self.fail(state.message or f"motion {state.status.value}")

    def terminate(self, new_status: Status) -> None:
        if new_status is Status.INVALID and getattr(self, "_started", False):
            self.robot.stop()
        self._started = False


class Gripper(MotionLeaf):
    """Open (opening 1), close (0) or set the gripper to an opening in [0, 1]."""

    moves_fingers = True

    def __init__(self, name: str, opening: Value | float, source: str | None = None):
        super().__init__(name, source)
        self.opening = opening

    def start_motion(self, env) -> None:
        opening = float(self.opening(env) if callable(self.opening) else self.opening)
        self.robot.set_gripper(opening)


class MoveHome(MotionLeaf):
    """Move the TCP to the robot's home pose along a straight min-jerk line (``duration`` [s] optional)."""

    def __init__(self, name: str, duration: Value | float | None = None, source: str | None = None):
        super().__init__(name, source)
        self.duration = duration

    def start_motion(self, env) -> None:
        duration = self.duration(env) if callable(self.duration) else self.duration
        robot = self.robot
        self.trajectory = min_jerk_line(robot.tcp_pose(), robot.home_pose, duration, robot.control_period,
                                        robot.gripper_opening())
        robot.execute(self.trajectory)


class Wait(Leaf):
    """RUNNING for ``seconds`` of robot time, then SUCCESS."""

    def __init__(self, name: str, seconds: Value | float, source: str | None = None):
        super().__init__(name, source)
        self.seconds = seconds

    def initialise(self) -> None:
        seconds = float(self.seconds(self.context.environment()) if callable(self.seconds) else self.seconds)
        self.deadline = self.robot.time + seconds
        self.feedback_message = f"until t={self.deadline:.2f} s"

    def update(self) -> Status:
        return Status.SUCCESS if self.robot.time >= self.deadline - 1e-9 else Status.RUNNING


class Look(Leaf):
    """Refresh perception; SUCCESS if every marker of ``markers`` is seen now, else FAILURE.

    ``markers`` are marker names or ids, or :data:`Value` callables giving one (marker parameters).
    """

    def __init__(self, name: str, markers=(), source: str | None = None):
        super().__init__(name, source)
        self.markers = tuple(markers)

    def update(self) -> Status:
        seen = self.context.look()
        env = self.context.environment()
        wanted = [m(env) if callable(m) else m for m in self.markers]
        missing = [m for m in wanted if self._id(m) not in seen]
        if missing:
            return self.fail(", ".join(f"marker '{m}' not visible" for m in missing))
        self.feedback_message = f"{len(seen)} marker(s) seen"
        return Status.SUCCESS

    def _id(self, name) -> int | None:
        try:
            return self.context.marker_id(name)
        except MarkerNotVisible:
            return None


class SetBlackboard(Leaf):
    """Write ``value`` (evaluated when the node runs) to blackboard variable ``key``, then each ``(key,
    value)`` of ``more`` in order, each evaluated after the writes before it; SUCCESS. A value that cannot be
    evaluated, or is not of the declared type of its entry (``types``: key -> type), fails the node (the
    writes before it are kept, as in a script)."""

    def __init__(self, name: str, key: str, value: Value, source: str | None = None,
                 more: list[tuple[str, Value]] | None = None, types: Mapping[str, str] | None = None):
        super().__init__(name, source)
        self.key, self.value = key, value
        self.assignments = [(key, value), *(more or [])]
        self.types = dict(types or {})
        self.blackboard: py_trees.blackboard.Client | None = None

    def setup(self, **kwargs: Any) -> None:
        super().setup(**kwargs)
        if self.blackboard is None:  # one client, however often the tree is set up (once per run)
            self.blackboard = self.attach_blackboard_client(name=self.name)
            for key in dict(self.assignments):
                self.blackboard.register_key(key=key, access=py_trees.common.Access.WRITE)

    def update(self) -> Status:
        written = []
        for key, value in self.assignments:
            try:
                result = value(self.context.environment())
                if key in self.types:
                    check_entry(key, result, self.types[key])
            except (MarkerNotVisible, BlackboardKeyMissing, NotInView) as missing:
                return self.fail(str(missing))
            except UserError as error:  # e.g. a division by zero at run time
                return self.fail(located(error, self.source))
            self.blackboard.set(key, result, overwrite=True)
            written.append(f"{key} = {result!r}")
        self.feedback_message = ", ".join(written)
        return Status.SUCCESS


class UserAction(Leaf):
    """An action registered from Python: ``function(robot, **arguments)`` returning True/False (one-shot)
    or a :class:`py_trees.common.Status`; called at every tick while it answers RUNNING."""

    def __init__(self, name: str, function: Callable[..., Any], arguments: dict[str, Value] | None = None,
                 source: str | None = None):
        super().__init__(name, source)
        self.function = function
        self.arguments = dict(arguments or {})

    def setup(self, **kwargs: Any) -> None:
        super().setup(**kwargs)
        for value in self.arguments.values():  # a port reads or writes through this run's context
            if isinstance(getattr(value, "value", None), InputPort | OutputPort):
                value.value.context = self.context

    def update(self) -> Status:
        env = self.context.environment()
        try:
            values = {key: value(env) for key, value in self.arguments.items()}
            result = self.function(self.robot, **values)
        except (MarkerNotVisible, BlackboardKeyMissing, NotInView) as missing:
            return self.fail(str(missing))
        except UserError as error:  # a value written to an output port of another type
            return self.fail(located(error, self.source))
        except Exception as error:  # user code: it fails the action, with the reason
            return self.fail(f"raised {type(error).__name__}: {error}")
        if isinstance(result, Status):
            return result
        return Status.SUCCESS if result is None or result else Status.FAILURE

    def terminate(self, new_status: Status) -> None:
        if new_status is Status.INVALID and self.status is Status.RUNNING:
            self.robot.stop()


def action_from_function(function: Callable[..., Any], name: str | None = None) -> Callable[..., UserAction]:
    """An action factory (for :func:`skilldsl.lang.registry.register_action`) from a plain function
    ``function(robot, **arguments)`` called at every tick while the action runs: it returns True/None
    (SUCCESS), False (FAILURE) or a :class:`py_trees.common.Status` (RUNNING to be called again)."""
    from skilldsl.nodes.context import constant

    def factory(**arguments: Any) -> UserAction:
        values = {key: constant(value) for key, value in arguments.items()}
        return UserAction(name or function.__name__, function, values)

    return factory
