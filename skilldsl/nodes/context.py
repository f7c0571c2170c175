"""What the leaves of a running tree share: the robot, the task's parameters, perception and the blackboard.

The runtime makes one :class:`RunContext` per run and hands it to every behaviour through
``BehaviourTree.setup(context=...)``. Leaves evaluate their expressions against
:meth:`RunContext.environment`, the only view of the world that expressions get (never the simulator's
ground truth): markers from perception (``robot.observe_markers``), task parameters, blackboard values and
the TCP pose.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import py_trees

from skilldsl.geometry import Pose
from skilldsl.robot.base import MarkerObservation, Robot

#: an argument of a leaf: evaluated against the environment each time the leaf starts
Value = Callable[["Environment"], Any]


class Constant:
    """A :data:`Value` that always evaluates to ``value`` (nodes may read ``value`` without evaluating)."""

    __slots__ = ("value",)

    def __init__(self, value: Any):
        self.value = value

    def __call__(self, env: Environment) -> Any:
        return self.value


def constant(value: Any) -> Value:
    """A :data:`Value` that always evaluates to ``value``."""
    return Constant(value)


class LazyValue:
    """A task parameter whose value needs the run (e.g. a pose of a marker): evaluated where it is used."""

    def __init__(self, value: Value):
        self.value = value

    def __call__(self, env: Environment) -> Any:
        return self.value(env)


class MarkerNotVisible(LookupError):
    """A goal expression needs a marker that perception does not see."""

    def __init__(self, name: str):
        super().__init__(f"marker '{name}' not visible")
        self.name = name

    def __str__(self) -> str:
        return self.args[0]


class NotInView(LookupError):
    """A condition needs something in the wrist image that is not there (a held container, a camera)."""


class BlackboardKeyMissing(LookupError):
    """An expression reads a blackboard variable that nothing has written yet."""

    def __str__(self) -> str:
        return f"blackboard variable '{self.args[0]}' is not set"


#: blackboard key -> its absolute name (computed once: conditions read the same keys at every tick)
_ABSOLUTE: dict[str, str] = {}


@dataclass
class RunContext:
    """Shared state of one run.

    ``params`` are the task parameters' values; ``marker_ids`` maps marker names used in expressions to
    ArUco ids (names that are integers are ids themselves). ``markers`` is the memory of the latest
    observation of each marker: refreshed by ``look`` and by every skill start, so that a goal can use a
    marker seen earlier and now out of view.
    """

    robot: Robot
    params: dict[str, Any] = field(default_factory=dict)
    marker_ids: dict[str, int] = field(default_factory=dict)
    markers: dict[int, MarkerObservation] = field(default_factory=dict)
    predicates: dict[str, Callable[..., bool]] = field(default_factory=dict)
    services: dict[str, Any] = field(default_factory=dict)
    #: blackboard key -> the value its declared entry starts with (written by :meth:`start_blackboard`)
    entries: dict[str, Any] = field(default_factory=dict)
    _contact: Any = field(default=None, repr=False)

    # perception ---------------------------------------------------------------------------------------
    def look(self) -> dict[int, MarkerObservation]:
        """Observe the markers now, remember them, and return what is currently seen."""
        seen = self.robot.observe_markers()
        self.markers.update(seen)
        return seen

    def contact(self):
        """The run's contact percept (:class:`~skilldsl.perception.contact.ContactMonitor`), made on first use;
        every motion leaf restarts it."""
        if self._contact is None:
            from skilldsl.perception.contact import ContactMonitor

            self._contact = ContactMonitor(self.robot)
        return self._contact

    def marker_id(self, name: str | int) -> int:
        """The ArUco id of a marker name (a declared marker, a marker parameter or a literal id)."""
        if isinstance(name, int) and not isinstance(name, bool):
            return name
        if name in self.marker_ids:
            return self.marker_ids[name]
        value = self.params.get(name)
        if isinstance(value, int) and not isinstance(value, bool):
            return value
        if isinstance(value, str) and value in self.marker_ids:  # a marker parameter naming a marker
            return self.marker_ids[value]
        try:
            return int(name)
        except (TypeError, ValueError):
            raise MarkerNotVisible(str(name)) from None

    def marker_name(self, marker_id: int) -> str:
        for name, known in self.marker_ids.items():
            if known == marker_id:
                return name
        return str(marker_id)

    # blackboard ---------------------------------------------------------------------------------------
    def read(self, key: str) -> Any:
        absolute = _ABSOLUTE.get(key)
        if absolute is None:
            absolute = _ABSOLUTE.setdefault(key, py_trees.blackboard.Blackboard.absolute_name("/", key))
        try:  # the storage itself: Blackboard.get checks and resolves the name again on every read
            return py_trees.blackboard.Blackboard.storage[absolute]
        except KeyError:
            raise BlackboardKeyMissing(key) from None

    def write(self, key: str, value: Any, writer: str = "skilldsl") -> None:
        """Write a blackboard variable through a client named ``writer`` (shows in the activity stream)."""
        client = py_trees.blackboard.Client(name=writer)
        client.register_key(key=key, access=py_trees.common.Access.WRITE)
        client.set(key, value, overwrite=True)
        client.unregister(clear=False)

    def start_blackboard(self) -> None:
        """Write the declared entries' defaults (the runtime does it on the cleared blackboard, first)."""
        for key, value in self.entries.items():
            self.write(key, value, writer="blackboard defaults")

    def environment(self) -> Environment:
        return Environment(self)


class Environment:
    """What an expression may read, evaluated lazily: the contract of :func:`skilldsl.lang.evaluate`.

    ``scope`` maps names (a subtree's parameters) to :data:`Value` callables (the call's arguments, which
    evaluate themselves in the caller's scope); they shadow the task's parameters. Scoping is lexical: a
    subtree body sees its own parameters and the task's, never its caller's.
    """

    def __init__(self, context: RunContext, scope: Mapping[str, Value] | None = None,
                 parent: Environment | None = None):
        self.context = context
        self.scope = scope or {}
        self.parent = parent
        #: where ``bb.`` names live (a :class:`~skilldsl.nodes.entries.BlackboardScope`); None: the task's
        self.entries = None
        self._looked: dict[int, MarkerObservation] | None = None
        self._frame = None

    def root(self) -> Environment:
        """The task-level environment (outside every subtree instance)."""
        env = self
        while env.parent is not None:
            env = env.parent
        return env

    def scoped(self, scope: Mapping[str, Value]) -> Environment:
        """An environment in which the names of ``scope`` (evaluated here) are parameters."""
        return Environment(self.context, scope, self)

    def _observe(self) -> dict[int, MarkerObservation]:
        """Markers seen now: perception runs once per environment (one node evaluation)."""
        root = self.root()
        if root._looked is None:
            root._looked = self.context.look()
        return root._looked

    def marker_pose(self, name: str | int) -> Pose:
        """Pose (base frame) of marker ``name`` from perception: seen now, else the last time it was seen."""
        self._observe()
        marker_id = self.context.marker_id(name)
        observation = self.context.markers.get(marker_id)
        if observation is None:
            raise MarkerNotVisible(str(name))
        return observation.pose

    def marker_visible(self, name: str | int) -> bool:
        """Whether perception sees marker ``name`` now (a remembered sighting does not count)."""
        seen = self._observe()
        try:
            return self.context.marker_id(name) in seen
        except MarkerNotVisible:
            return False

    def holding(self) -> bool:
        return bool(self.context.robot.holding())

    def camera_frame(self):
        """The wrist image of now: taken once per environment (one node evaluation), like the markers."""
        root = self.root()
        if root._frame is None:
            root._frame = self.context.robot.camera_frame()
            if root._frame is None:
                raise NotInView("the robot has no wrist camera")
        return root._frame

    def depth_frame(self):
        """The wrist image of now, which must have depth (an RGB-D camera): else the percept is not in view."""
        frame = self.camera_frame()
        if frame.depth is None:
            raise NotInView("the wrist camera gives no depth image (a colour camera); this percept needs RGB-D")
        return frame

    def particles_in(self, region: Pose, extents) -> float:
        """The particles the wrist camera sees now inside the box region on ``region`` (floor centre) with
        ``extents`` (half x, half y, height) in its axes (:mod:`skilldsl.perception.particles`)."""
        from skilldsl.perception.particles import particles_in_region

        half_x, half_y, height = (float(v) for v in np.asarray(extents, dtype=float).ravel())
        return particles_in_region(self.depth_frame(), region, half_x, half_y, height)

    def tilt(self, name: str | int) -> float:
        """The angle [rad] between the z axis of marker ``name`` seen now and the base's z axis."""
        seen = self._observe()
        marker_id = self.context.marker_id(name)
        if marker_id not in seen:
            raise MarkerNotVisible(str(name))
        z_axis = seen[marker_id].pose.rotation.apply([0.0, 0.0, 1.0])
        return float(np.arccos(np.clip(z_axis[2], -1.0, 1.0)))

    def held_tilt(self) -> float:
        """The tilt [rad] of the container held in the gripper, from the wrist depth image of its walls
        (:mod:`skilldsl.perception.held_tilt`)."""
        from skilldsl.perception.held_tilt import NoContainerInView, held_tilt_deg

        robot = self.context.robot
        try:
            if hasattr(robot, "held_tilt"):  # a robot that knows without a camera (the kinematic dry run)
                return float(robot.held_tilt())
            return float(np.radians(held_tilt_deg(self.depth_frame())))
        except (NoContainerInView, LookupError) as missing:
            raise NotInView(str(missing)) from None

    def held_offset(self) -> np.ndarray:
        """The vector [m] (3,) from the TCP to the held container's axis, across it, from the wrist depth image
        of its walls (:mod:`skilldsl.perception.held_offset`)."""
        from skilldsl.perception.held_offset import held_offset
        from skilldsl.perception.held_tilt import NoContainerInView

        robot = self.context.robot
        try:
            if hasattr(robot, "held_offset"):  # a robot that knows without a camera (the kinematic dry run)
                return np.asarray(robot.held_offset(), dtype=float)
            return held_offset(self.camera_frame(), self.tcp_pose())
        except (NoContainerInView, LookupError) as missing:
            raise NotInView(str(missing)) from None

    def contact(self) -> float:
        """The largest unexpected wrist force [N] since the current motion began (the last one, between
        motions): :mod:`skilldsl.perception.contact`."""
        monitor = self.context.contact()
        monitor.read()
        return monitor.peak

    def force(self) -> np.ndarray:
        """Wrist force [N] (3,)."""
        return np.asarray(self.context.robot.force(), dtype=float)

    def torque(self) -> np.ndarray:
        """Wrist torque [N m] (3,)."""
        return np.asarray(self.context.robot.wrench(), dtype=float)[3:]

    def param(self, name: str) -> Any:
        if name in self.scope:
            return self.scope[name](self)
        if self.parent is not None:  # lexical scoping: a subtree sees its own parameters and the task's
            return self.root().param(name)
        try:
            value = self.context.params[name]
        except KeyError:
            raise KeyError(f"unknown parameter '{name}'") from None
        return value(self) if isinstance(value, LazyValue) else value

    def blackboard(self, key: str) -> Any:
        if self.entries is None:
            return self.context.read(key)
        target = self.entries.resolve(key)
        if not isinstance(target, str):  # an input port given an expression: evaluated where it was given
            return target(self.root())
        try:
            return self.context.read(target)
        except BlackboardKeyMissing:
            raise BlackboardKeyMissing(key) from None

    def predicate(self, name: str, args: list) -> bool:
        """A user-registered condition: ``function(env, *args) -> bool`` (see :mod:`skilldsl.lang.registry`)."""
        function = self.context.predicates.get(name)
        if function is None:
            raise KeyError(f"unknown condition '{name}'")
        return bool(function(self, *args))

    @property
    def robot(self) -> Robot:
        return self.context.robot

    def tcp_pose(self) -> Pose:
        return self.context.robot.tcp_pose()

    def home_pose(self) -> Pose:
        return self.context.robot.home_pose
