"""The PyBullet cell (an arm of a robot file, the xArm6 by default) as a :class:`skilldsl.robot.Robot`.

Clock: the robot's time is simulation time (physics steps of ``time_step``, 10 ms by default). ``advance``
steps the physics. A trajectory is checked and solved into a joint plan before it runs (IK every
``SafetyLimits.plan_period``, 40 ms); the joint targets are interpolated at every physics step (the servo
loop); monitors (tracking error, gripper, grasp, step callbacks) run every ``control_period`` (20 ms).
Defaults were chosen for speed with fidelity: 100 Hz physics with 5 solver iterations (4 passes over the
joints and motors in each) keeps grasps and pours intact, tracks 10 s lines and circles within about 2 mm /
0.6 deg (1 mm RMS), and runs a POUR_DRINK episode, camera included, over 10x faster than real time (see
benchmarks/bench_sim.py).

Sensing is the robot's own: joint encoders (TCP by forward kinematics), finger joint angles and finger pad
contacts (``holding``), the wrist F/T sensor (``wrench``), and the wrist RGB-D camera whose images
perception turns into marker poses (``observe_markers``). Nothing here reads object poses for control;
ground truth for scoring lives in :mod:`skilldsl.sim.scoring`.

>>> robot = PyBulletRobot(seed=0)
>>> robot.advance(0.1); round(robot.time, 6)
0.1
>>> robot.close()
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from skilldsl.demos import Trajectory
from skilldsl.geometry import Pose, pose_distance
from skilldsl.robot.base import CameraFrame, MarkerObservation, MotionRefused, MotionState, MotionStatus, Robot
from skilldsl.scenes.fixtures import PhysicsSpec
from skilldsl.sim.arm import Arm, ArmGains
from skilldsl.sim.description import RobotDescription, load_robot
from skilldsl.sim.kinematics import ArmKinematics
from skilldsl.sim.objects import GraspAssist
from skilldsl.sim.safety import CartesianPath, JointPlan, SafetyLimits, plan_motion
from skilldsl.sim.scene import Scene, SceneSpec, add_fixtures, build_scene, load_scene, world_table
from skilldsl.sim.start import placed_joints, start_joints
from skilldsl.sim.world import World, WorldConfig
from skilldsl.sim.wrench import WrenchSensor

#: metres of finger gap per radian of the xArm6's gripper joints (83 mm over 0.85 rad)
_XARM6_M_PER_RAD = 0.083 / 0.85
#: a gripper request that differs from the last by less than this [m] is not sent to the motors again
_RECOMMAND_GAP = 1e-4 * _XARM6_M_PER_RAD


@dataclass(frozen=True)
class RobotConfig:
    """Settings of the simulated robot.

    ``control_period`` [s] (a multiple of the physics step); ``tracking_abort_m`` aborts a motion whose TCP
    falls this far behind the plan; ``settle_*`` decide when a finished trajectory has arrived;
    ``camera_width``/``camera_height`` [px] and ``observation_frames`` set perception's images;
    ``force_noise``/``torque_noise`` are the F/T sensor's noise standard deviations [N, N m].

    The physics of the cell: ``time_step`` [s], ``solver_iterations``, ``joint_iterations`` and
    ``rolling_friction`` (of particles and containers; see :class:`~skilldsl.sim.world.WorldConfig`), and
    ``welded_finger_contacts`` (whether the gripper's links still collide with an object the grasp assist
    holds). The defaults are the cheapest settings measured to give the campaigns the same rates
    (docs/performance.md, issue 29). ``objects_sleep`` puts the scene's objects and particles to sleep once
    the scene is set up: at rest they cost no physics until an awake body touches them (Bullet wakes the
    island) or a disturbance moves them (judged on the dev split's campaigns, docs/performance.md).
    """

    time_step: float = 0.01
    solver_iterations: int = 5
    joint_iterations: int = 4
    rolling_friction: bool = False
    welded_finger_contacts: bool = False
    objects_sleep: bool = True
    control_period: float = 0.02
    tracking_abort_m: float = 0.04
    settle_position_m: float = 0.0015
    settle_angle_deg: float = 0.5
    settle_timeout_s: float = 1.0
    arrive_tolerance_m: float = 0.01
    gripper_timeout_s: float = 3.0
    camera_width: int = 400
    camera_height: int = 300
    observation_frames: int = 2
    camera_rgb_noise: float = 2.0        # std of pixel noise [intensity levels]
    camera_depth_noise: float = 0.0005   # std of depth noise [m]
    # gripper thresholds, in metres between the finger pads (tuned on the xArm6 in its joint units: they are
    # those values exactly, at its 83 mm over 0.85 rad)
    grasp_squeeze: float = 0.0        # how far each finger closes past where it stopped on a welded grasp
    release_margin: float = 0.05 * _XARM6_M_PER_RAD   # a request must open beyond the fingers to release a weld
    squeeze_gap: float = 0.02 * _XARM6_M_PER_RAD      # a target this far inside the fingers squeezes them
    closed_gap: float = 0.03 * _XARM6_M_PER_RAD       # fingers closer than this hold nothing between them
    reached_gap: float = 0.01 * _XARM6_M_PER_RAD      # fingers this close to the target have reached it
    still_speed: float = 0.02 * _XARM6_M_PER_RAD      # [m/s] fingers slower than this have stopped
    force_noise: float = 0.05
    torque_noise: float = 0.003
    hand_eye: Pose = load_robot().camera_mount
    gains: ArmGains = ArmGains()
    safety: SafetyLimits = SafetyLimits()

    @classmethod
    def for_arm(cls, description: RobotDescription, **settings) -> RobotConfig:
        """The settings of an arm's robot file (camera mount and image size, gripper force, speed and finger
        friction) with ``settings`` on top; for the xArm6 the same as ``RobotConfig()``."""
        gains = ArmGains(gripper_force=description.gripper_force, gripper_speed=description.gripper_speed,
                         finger_friction=description.finger_friction)
        return cls(**{"hand_eye": description.camera_mount, "camera_width": description.camera_width,
                      "camera_height": description.camera_height, "gains": gains, **settings})


class PyBulletRobot(Robot):
    """An arm (the xArm6 unless ``arm`` says otherwise) + gripper + wrist camera + wrist F/T sensor in a PyBullet
    cell built from ``scene``.

    ``scene`` is anything :func:`~skilldsl.sim.scene.load_scene` takes: a
    :class:`~skilldsl.sim.scene.SceneSpec`, a dict, ``"scenario1"``..``"scenario4"``, ``"random<seed>"``, a scene
    file, or None for an empty table. ``arm`` is the robot: a shipped name (default ``xarm6``), a robot file
    or a :class:`~skilldsl.sim.description.RobotDescription` (docs/robots.md); ``config`` defaults to its
    settings (:meth:`RobotConfig.for_arm`). Everything is a pure function of (scene, seed, arm, config): the
    same inputs give the same episode. ``gui=True`` opens PyBullet's window (needs a display).
    """

    def __init__(self, scene: SceneSpec | dict | str | None = None, seed: int = 0, config: RobotConfig | None = None,
                 gui: bool = False, q0: np.ndarray | None = None, arm: str | RobotDescription | None = None) -> None:
        self.description = load_robot(arm)
        self.config = config or RobotConfig.for_arm(self.description)
        steps = self.config.control_period / self.config.time_step
        if abs(steps - round(steps)) > 1e-6 or round(steps) < 1:
            raise ValueError("control_period must be a whole number of physics steps")
        self._steps_per_control = int(round(steps))
        self.control_period = self.config.control_period
        self.seed = int(seed)
        spec = load_scene(scene, "pybullet")
        self.kinematics = ArmKinematics(description=self.description)
        try:
            q0 = start_joints(spec, self.description, self.kinematics) if q0 is None else q0
        except ValueError:
            self.kinematics.close()
            raise
        physics = spec.physics or PhysicsSpec()
        self.world = World(WorldConfig(time_step=self.config.time_step,
                                       solver_iterations=physics.solver_iterations or self.config.solver_iterations,
                                       joint_iterations=physics.joint_iterations or self.config.joint_iterations,
                                       rolling_friction=self.config.rolling_friction, seed=self.seed, gui=gui,
                                       **world_table(spec)))
        self.arm = Arm(self.world, q0, self.config.gains, description=self.description)
        self._home = self.kinematics.fk(self.description.home_q)
        held_apart = () if self.config.welded_finger_contacts else self.arm.joints.gripper
        self.grasp = GraspAssist(self.world, self.arm.body, self.arm.joints.flange_link, contactless_links=held_apart)
        self.scene: Scene = build_scene(self.world, spec, self.world.rng)
        self.grasp.assisted = {o.body for o in self.scene.objects.values() if o.assist_grasp}
        self.wrench_sensor = WrenchSensor(self.arm, self.config.force_noise, self.config.torque_noise,
                                          np.random.default_rng([self.seed, 1]))
        self.tare = np.zeros(6)      # the zero of the F/T sensor (a scene's tool with ``tare``: its reading at rest)
        self._callbacks: list[Callable[[PyBulletRobot], None]] = []
        self._physics_callbacks: list[Callable[[PyBulletRobot], None]] = []
        self._observation_callbacks: list[Callable[[list[CameraFrame], dict[int, MarkerObservation]], None]] = []
        if gui:
            from skilldsl.sim.markers import sync_markers

            self._callbacks.append(lambda robot: sync_markers(robot.scene.markers.values()))
        self._camera = None
        self._detector = None
        self._target_steps = 0
        self._settle()
        self._reset_motion_state()
        self._add_fixtures(spec)
        if self.config.objects_sleep:
            self.world.sleep([body for item in self.scene.objects.values() for body in item.bodies()])

    # -- setup ----------------------------------------------------------------------------------------------
    def _add_fixtures(self, spec: SceneSpec) -> None:
        """Once the scene has settled: the arm placed at its start (if the scene says so), the tool, patches
        and scattered parts; the placed arm's rest before the clock starts (``start.settle_s``), then
        ``settle_s`` on the clock, and the sensor zeroed if the tool asks for it."""
        try:
            placed = placed_joints(spec, self.description, self.kinematics)
            if placed is not None:
                self.arm.reset(placed)
            add_fixtures(self.world, self.scene, self.arm, self.seed)
        except ValueError:
            self.close()
            raise
        if placed is not None and spec.start.settle_s:
            self._settle(spec.start.settle_s)
            self._reset_motion_state()     # the arm holds where it came to rest
        if spec.settle_s:
            self.advance(spec.settle_s)
        if spec.tool is not None and spec.tool.tare:   # as one zeroes a real sensor after mounting a tool
            self.tare = np.mean([self.wrench_sensor.read_noiseless() for _ in range(5)], axis=0)

    def _settle(self, seconds: float = 0.3) -> None:
        """Let objects and particles come to rest before the clock starts (setup, not episode time)."""
        self.world.step(int(round(seconds / self.config.time_step)))
        self._time_origin = self.world.steps

    def _reset_motion_state(self) -> None:
        q, _, grip = self.arm.joint_state()
        self._hold_q = q
        self._plan: JointPlan | None = None
        self._path: CartesianPath | None = None
        self._plan_start = 0.0
        self._gripper_target = self._motor_q = grip
        self.arm.command_gripper(grip)
        self._grip_previous = grip
        self._gripper_kind = False
        self._gripper_started = 0.0
        self._still_ticks = 0
        self._motion = MotionState(MotionStatus.IDLE)
        self.tracking_error = (0.0, 0.0)     # current (position [m], angle [deg]) error of the active motion
        self.max_tracking_error = (0.0, 0.0)

    def add_step_callback(self, callback: Callable[[PyBulletRobot], None], every: str = "control") -> None:
        """Call ``callback(robot)`` after every control step (scoring monitors, recorders, GUIs), or with
        ``every="physics"`` before every physics step (disturbances: ``pybullet.applyExternalForce`` lasts one
        step)."""
        if every == "control":
            self._callbacks.append(callback)
        elif every == "physics":
            self._physics_callbacks.append(callback)
        else:
            raise ValueError(f"every must be 'control' or 'physics', not {every!r}")

    def add_observation_callback(self, callback: Callable[[list[CameraFrame], dict[int, MarkerObservation]], None]
                                 ) -> None:
        """Call ``callback(frames, markers)`` after every :meth:`observe_markers` with the wrist images it took
        and what perception made of them, and after every :meth:`camera_frame` with its image and no markers
        (recorders; the callback must not change either)."""
        self._observation_callbacks.append(callback)

    # -- clock --------------------------------------------------------------------------------------------------
    @property
    def time(self) -> float:
        return (self.world.steps - self._time_origin) * self.config.time_step

    def advance(self, seconds: float) -> None:
        """Step the physics for ``seconds`` [s], tracking the active motion at the servo rate."""
        if seconds < 0:
            raise ValueError("cannot advance by a negative time")
        self._target_steps += seconds / self.config.time_step
        goal = int(round(self._target_steps))
        while self.world.steps - self._time_origin < goal:
            self._servo()
            for callback in self._physics_callbacks:
                callback(self)
            self.world.step()
            if (self.world.steps - self._time_origin) % self._steps_per_control == 0:
                self._control_tick()

    def _servo(self) -> None:
        if self._plan is not None:
            q, qd = self._plan.joints_at(self.time - self._plan_start)
            self.arm.command_arm(q, qd)

    # -- arm --------------------------------------------------------------------------------------------------
    def tcp_pose(self) -> Pose:
        return self.arm.tcp_pose()

    @property
    def home_pose(self) -> Pose:
        return self._home

    def execute(self, trajectory: Trajectory) -> None:
        """Check ``trajectory`` (see :mod:`skilldsl.sim.safety`) and start tracking it; refuse it unmoved."""
        q, _, _ = self.arm.joint_state()
        try:
            plan = plan_motion(trajectory, self.kinematics, q, self.tcp_pose(), self.config.safety)
        except MotionRefused as refusal:
            self._motion = MotionState(MotionStatus.FAILED, str(refusal))
            raise
        self._plan, self._path, self._plan_start = plan, CartesianPath(plan.trajectory), self.time
        self._gripper_kind = False
        self._motion = MotionState(MotionStatus.RUNNING)
        self.tracking_error = self.max_tracking_error = (0.0, 0.0)
        self._follow_gripper_channel(0.0)

    def motion(self) -> MotionState:
        return self._motion

    def stop(self) -> None:
        """Halt now: the arm holds its measured joints, the fingers stay where they are."""
        q, _, grip = self.arm.joint_state()
        self._plan, self._path = None, None
        self._hold_q = q
        self.arm.command_arm(q)
        self._command_gripper(grip)
        self._gripper_kind = False
        self._motion = MotionState(MotionStatus.IDLE)

    def servo(self, q: np.ndarray) -> None:
        """Hold the arm at joint angles ``q`` [rad]: targets streamed by an outside controller (the simulated
        xArm controller of a dry run, :mod:`skilldsl.xarm.controller`), which does its own checks. Ends any
        trajectory; the motors head there from the next physics step; the gripper is left as it is."""
        if self._plan is not None:
            self._plan, self._path = None, None
            self._motion = MotionState(MotionStatus.IDLE)
        self._hold_q = np.asarray(q, dtype=float)
        self.arm.command_arm(self._hold_q)

    def _finish_plan(self, status: MotionStatus, message: str = "") -> None:
        q, _, _ = self.arm.joint_state()
        if status is MotionStatus.SUCCEEDED:
            self._hold_q = self._plan.q[-1]
        else:
            self._hold_q = q
        self.arm.command_arm(self._hold_q)
        self._plan, self._path = None, None
        self._motion = MotionState(status, message)

    def _track(self, grip: float) -> None:
        elapsed = self.time - self._plan_start
        position, quaternion = self._path.state_at(min(elapsed, self._plan.duration))
        pos_err, ang_err = pose_distance(*self.arm.tcp_state(), position.tolist(), quaternion.tolist())
        self.tracking_error = (pos_err, ang_err)
        self.max_tracking_error = (max(self.max_tracking_error[0], pos_err), max(self.max_tracking_error[1], ang_err))
        self._follow_gripper_channel(elapsed, grip)
        cfg = self.config
        if pos_err > cfg.tracking_abort_m:
            self._finish_plan(MotionStatus.FAILED, f"tracking lost: the TCP is {pos_err * 100:.1f} cm from the "
                                                   f"plan at t={elapsed:.2f} s (blocked or in collision)")
        elif elapsed >= self._plan.duration:
            settled = pos_err < cfg.settle_position_m and ang_err < cfg.settle_angle_deg
            if settled and self._gripper_settled():
                self._finish_plan(MotionStatus.SUCCEEDED)
            elif elapsed >= self._plan.duration + cfg.settle_timeout_s:
                if pos_err < cfg.arrive_tolerance_m:
                    self._finish_plan(MotionStatus.SUCCEEDED)
                else:
                    self._finish_plan(MotionStatus.FAILED, f"did not reach the goal: {pos_err * 100:.1f} cm away")

    # -- gripper ------------------------------------------------------------------------------------------------
    def set_gripper(self, opening: float) -> None:
        """Move the fingers towards ``opening`` in [0, 1] (1 = open) with the gripper force; ends the arm
        motion (the arm holds its pose). Succeeds when the fingers stop (at the target or on an object)."""
        if not 0.0 <= opening <= 1.0:
            raise MotionRefused(f"refused: gripper opening must be in [0, 1], got {opening}")
        if self._plan is not None:
            self._finish_plan(MotionStatus.IDLE)
        self._command_gripper(self.description.gripper_q(opening))
        self._gripper_kind = True
        self._gripper_started = self.time
        self._still_ticks = 0
        self._motion = MotionState(MotionStatus.RUNNING)

    def _command_gripper(self, q: float, grip: float | None = None) -> None:
        """Request gripper joint value ``q``. On a welded grasp the fingers stay where they stopped on the
        object unless the request opens them by more than ``release_margin`` beyond where they are: a
        trajectory's gripper channel still ramping towards closed must not squeeze them on through the
        object's walls, and one that carries the measured opening (``move home`` while holding) keeps the
        grip. A request that opens them releases the weld. ``grip`` is the measured gripper joint value if the
        caller has read it since the last physics step."""
        self._gripper_target = q
        gap = self.description.gripper_gap
        if self.grasp.constraint is not None:
            if grip is None:
                grip = self.arm.joint_state()[2]
            if gap(q) <= gap(grip) + self.config.release_margin:
                return
            self.grasp.release()
        if abs(gap(q) - gap(self._motor_q)) > _RECOMMAND_GAP:
            self.arm.command_gripper(q)
            self._motor_q = q

    def _follow_gripper_channel(self, elapsed: float, grip: float | None = None) -> None:
        self._command_gripper(self.description.gripper_q(self._path.gripper_at(elapsed)), grip)

    def _gripper_settled(self) -> bool:
        return self._still_ticks >= 3

    def _update_gripper_motion(self, grip_q: float, grip_speed: float) -> None:
        """``grip_speed``: how fast the gap changes [m/s]."""
        gap = self.description.gripper_gap
        reached = abs(gap(grip_q) - gap(self._gripper_target)) < self.config.reached_gap
        self._still_ticks = self._still_ticks + 1 if (reached or grip_speed < self.config.still_speed) else 0
        if not self._gripper_kind or self._motion.status is not MotionStatus.RUNNING:
            return
        if self._gripper_settled() or self.time - self._gripper_started > self.config.gripper_timeout_s:
            self._motion = MotionState(MotionStatus.SUCCEEDED)
            self._gripper_kind = False

    def _squeezing(self, grip: float) -> bool:
        """The fingers are commanded closer than they are (by more than ``squeeze_gap``)."""
        gap = self.description.gripper_gap
        return gap(self._gripper_target) < gap(grip) - self.config.squeeze_gap

    def gripper_opening(self) -> float:
        return self.description.gripper_opening(self.arm.joint_state()[2])

    def holding(self) -> bool:
        """Closed on something: the grip made when both pads touched the object still holds, or the fingers
        are commanded to squeeze, stopped short of closed, with both pads in contact."""
        if self.grasp.constraint is not None:
            return True
        grip = self.arm.joint_state()[2]
        if not self._squeezing(grip) or self.description.gripper_gap(grip) < self.config.closed_gap:
            return False
        left, right = self.arm.finger_contacts()
        return bool(left and right)

    # -- control tick -----------------------------------------------------------------------------------------
    def _control_tick(self) -> None:
        grip = self.arm.gripper_position()
        gap = self.description.gripper_gap
        grip_speed = abs(gap(grip) - gap(self._grip_previous)) / self.control_period
        self._grip_previous = grip
        self._update_gripper_motion(grip, grip_speed)
        if self._squeezing(grip) and self.grasp.constraint is None:
            left, right = self.arm.finger_contacts()
            self.grasp.update(True, left, right)
            if self.grasp.constraint is not None:
                # Like a force-limited gripper stopping on contact: hold each finger joint where it met the
                # object (the weld holds the object) instead of squeezing on through its walls.
                squeeze = self.description.gripper_travel(self.config.grasp_squeeze)
                self._motor_q = float(np.mean(self.arm.hold_gripper(squeeze)))
        if self._plan is not None:
            self._track(grip)
        for callback in self._callbacks:
            callback(self)

    # -- sensors ------------------------------------------------------------------------------------------------
    def wrench(self) -> np.ndarray:
        """External wrench on the tool [Fx, Fy, Fz, Tx, Ty, Tz] (N, N m) in the base frame, about the flange,
        gravity- and tool-compensated (see :class:`skilldsl.sim.wrench.WrenchSensor`), and zeroed with a mounted
        tool when the scene's tool says ``tare``."""
        return self.wrench_sensor.read() - self.tare

    def force(self) -> np.ndarray:
        """``wrench()[:3]``, the same reading without computing its torques."""
        return self.wrench_sensor.read_force() - self.tare[:3]

    @property
    def camera(self):
        """The wrist :class:`~skilldsl.sim.camera.WristCamera` (created on first use)."""
        if self._camera is None:
            from skilldsl.sim.camera import WristCamera

            self._camera = WristCamera(self.world.client, self.config.camera_width, self.config.camera_height,
                                       fov_deg=self.description.camera_fov_deg,
                                       hand_eye=self.config.hand_eye, markers=list(self.scene.markers.values()),
                                       rgb_noise_std=self.config.camera_rgb_noise,
                                       depth_noise_std_m=self.config.camera_depth_noise, seed=self.seed,
                                       # a GUI window would show the culled links flicker
                                       culled_bodies=None if self.world.config.gui else [self.arm.body])
        return self._camera

    def camera_frame(self) -> CameraFrame:
        """An RGB-D image from the wrist camera at the current TCP pose (from the joint encoders)."""
        frame = self.camera.capture(self.tcp_pose(), self.time)
        for callback in self._observation_callbacks:
            callback([frame], {})
        return frame

    def observe_markers(self) -> dict[int, MarkerObservation]:
        """Markers detected in ``observation_frames`` fresh wrist images (perception only, never ground truth)."""
        if self._detector is None:
            from skilldsl.perception.aruco import MarkerDetector

            self._detector = MarkerDetector(marker_sizes=self.scene.marker_sizes())
        frames = self.camera.capture_frames(self.tcp_pose(), self.config.observation_frames, self.time)
        markers = self._detector.observe(frames)
        for callback in self._observation_callbacks:
            callback(frames, markers)
        return markers

    def close(self) -> None:
        self.world.close()
        self.kinematics.close()

    def __enter__(self) -> PyBulletRobot:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
