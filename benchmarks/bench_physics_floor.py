"""How far an episode is from its physics floor: the whole episode against its own physics stepped alone.

For each cell, in one process: (a) the full episode headless on PyBullet (scene set-up, camera, perception,
planning, the tree), with every call that changes the physics world logged (scene building, joint motor
targets, gripper commands, grasp welds, pushes, the physics steps); then (b) the log replayed in a fresh
PyBullet client: the same scene built by the same calls and the same number of physics steps with the arm
following the same joint targets, and nothing else (no sensing, no camera, no IK, no tree). The replay
must end in exactly the state the episode ended in (every body's pose and every joint's angle), which the
script checks, so (b) is the same physics as (a).

Cells: POUR_DRINK on each study scenario (tasks/pour_drink.task, models trained beforehand and loaded
outside the timed episode), the wiping task (tasks/wipe_table.task, one seed) and one peg-in-ring trial
(tasks/peg_ring.task). Prints per episode where the wall time of (a) goes, (b), the ratio (a)/(b) and
simulated time / wall time; the last line is the median ratio over the POUR_DRINK scenarios::

    python benchmarks/bench_physics_floor.py [--cells pour wipe peg] [--scenarios 1 2 3 4] [--repeat 1] [--tick-hz 50]

With ``--repeat N`` each episode runs N times and the medians are printed. Episodes run with the native thread
pools at one thread, as the campaigns run them (``skilldsl.evaluation.threads.one_thread``).
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from collections import defaultdict
from pathlib import Path

import pybullet

from skilldsl.runtime.loop import DEFAULT_TICK_HZ

ROOT = Path(__file__).resolve().parents[1]

#: pybullet functions that change a physics world (everything else the code calls only reads it or renders)
MUTATORS = (
    "resetSimulation", "setAdditionalSearchPath", "setTimeStep", "setPhysicsEngineParameter", "setGravity",
    "loadURDF", "createCollisionShape", "createCollisionShapeArray", "createVisualShape",
    "createVisualShapeArray", "createMultiBody", "changeDynamics", "changeVisualShape", "loadTexture",
    "resetJointState", "resetJointStatesMultiDof", "resetBasePositionAndOrientation", "resetBaseVelocity",
    "enableJointForceTorqueSensor", "setJointMotorControl2", "setJointMotorControlArray", "createConstraint",
    "changeConstraint", "removeConstraint", "removeBody", "setCollisionFilterPair", "applyExternalForce",
    "applyExternalTorque", "stepSimulation",
)
#: pybullet calls timed as parts of the episode
TIMED_CALLS = {"stepSimulation": "physics", "getCameraImage": "render", "loadURDF": "urdf loading"}


class PhysicsLog:
    """While active, logs every :data:`MUTATORS` call (with its client and result) and times :data:`TIMED_CALLS`;
    on ``disconnect`` it keeps the final state of the client being disconnected."""

    def __init__(self) -> None:
        self.calls: list[tuple[str, tuple, dict, object]] = []
        self.seconds: dict[str, float] = defaultdict(float)
        self.final_states: dict[int, list] = {}
        self._originals: dict[str, object] = {}

    def __enter__(self) -> PhysicsLog:
        for name in {*MUTATORS, *TIMED_CALLS, "disconnect"}:
            self._originals[name] = original = getattr(pybullet, name)
            setattr(pybullet, name, self._wrapper(name, original))
        return self

    def __exit__(self, *exc) -> None:
        for name, original in self._originals.items():
            setattr(pybullet, name, original)

    def _wrapper(self, name: str, original):
        logged, label = name in MUTATORS, TIMED_CALLS.get(name)
        calls, seconds = self.calls, self.seconds

        def call(*args, **kwargs):
            if name == "disconnect":
                client = kwargs.get("physicsClientId", args[0] if args else 0)
                self.final_states[client] = world_state(client, created_bodies(calls, client))
            start = time.perf_counter()
            result = original(*args, **kwargs)
            if label:
                seconds[label] += time.perf_counter() - start
            if logged:
                calls.append((name, args, kwargs, result))
            return result

        return call

    def stepping_client(self) -> int:
        """The client that stepped (the cell's world; the IK's private client never steps)."""
        clients = {kwargs.get("physicsClientId", 0) for name, _, kwargs, _ in self.calls if name == "stepSimulation"}
        if len(clients) != 1:
            raise RuntimeError(f"expected one stepped physics client, got {sorted(clients)}")
        return clients.pop()


def world_state(client: int, bodies: list[int]) -> list:
    """The base pose of every body in ``bodies`` and the angle and speed of each of its joints in ``client``
    (exact floats). pybullet's getNumBodies does not count bodies created with maximal coordinates (the
    particles), so the bodies come from the log."""
    state = []
    for body in bodies:
        state.append(pybullet.getBasePositionAndOrientation(body, physicsClientId=client))
        state.append(pybullet.getBaseVelocity(body, physicsClientId=client))
        joints = pybullet.getNumJoints(body, physicsClientId=client)
        if joints:
            state.append([s[:2] for s in pybullet.getJointStates(body, range(joints), physicsClientId=client)])
    return state


def created_bodies(calls, client: int) -> list[int]:
    """Bodies the logged calls created in ``client`` and did not remove."""
    bodies, removed = [], set()
    for name, args, kwargs, result in calls:
        if kwargs.get("physicsClientId", 0) != client:
            continue
        if name in ("loadURDF", "createMultiBody"):
            bodies += list(result) if isinstance(result, (list, tuple)) else [result]
        elif name == "removeBody":
            removed.add(args[0] if args else kwargs["bodyUniqueId"])
    return [b for b in bodies if b not in removed]


def replay(log: PhysicsLog) -> dict:
    """(b): the logged calls of the stepped client, in a fresh DIRECT client; timings and the final state."""
    from skilldsl.sim.world import quiet_stderr

    source = log.stepping_client()
    calls = [(getattr(pybullet, name), name, args, kwargs, result) for name, args, kwargs, result in log.calls
             if kwargs.get("physicsClientId", 0) == source]
    seconds: dict[str, float] = defaultdict(float)
    start, cpu = time.perf_counter(), time.process_time()
    client = pybullet.connect(pybullet.DIRECT)
    try:
        with quiet_stderr():
            for function, name, args, kwargs, expected in calls:
                begin = time.perf_counter()
                result = function(*args, **{**kwargs, "physicsClientId": client})
                seconds["physics" if name == "stepSimulation" else "commands" if "Control" in name or
                        "Constraint" in name or name.startswith("apply") else "set-up"] += time.perf_counter() - begin
                if name.startswith(("create", "load")) and result != expected:
                    raise RuntimeError(f"replay diverged: {name} gave {result}, the episode {expected}")
        wall, cpu = time.perf_counter() - start, time.process_time() - cpu
        state = world_state(client, created_bodies(log.calls, source))
    finally:
        pybullet.disconnect(physicsClientId=client)
    steps = sum(1 for _, name, *_ in calls if name == "stepSimulation")
    return {"wall": wall, "cpu": cpu, "steps": steps, "state": state, "source": source, **seconds}


# -- the cells --------------------------------------------------------------------------------------------------
def pour_episode(scenario: int, tick_hz: float = DEFAULT_TICK_HZ):
    """A function running POUR_DRINK on study scenario ``scenario`` as ``skilldsl run --robot pybullet`` does
    (the models loaded beforehand), the tree ticked at ``tick_hz`` of robot time; returns (status, simulated
    seconds)."""
    from skilldsl.api import run_task
    from skilldsl.sim.scene import study_scenarios

    compiled = compiled_with_models(ROOT / "tasks" / "pour_drink.task")

    def episode():
        from skilldsl.sim import PyBulletRobot

        robot = PyBulletRobot(study_scenarios()[scenario - 1], seed=scenario)
        try:
            result = run_task(compiled, robot=robot, seed=scenario, tick_hz=tick_hz)
            return result.status, robot.time
        finally:
            robot.close()

    return episode


def compiled_with_models(task_path: Path):
    """The compiled task with its skills' models loaded (or trained): outside the timed episodes, this also
    imports what loading a model imports."""
    from skilldsl.api import compile as compile_task
    from skilldsl.api import load_task
    from skilldsl.nodes import SkillAction

    compiled = compile_task(load_task(task_path))
    for node in compiled.root.iterate():
        if isinstance(node, SkillAction):
            node.binding.encoder()
    return compiled


def wipe_episode(seed: int = 0):
    """A wiping episode as the wiping campaign runs one (compiling the task and loading its models
    included); the first compile, outside the timed episode, imports the modules and warms the caches."""
    import skilldsl.wiping  # noqa: F401 - registers the wiping leaves

    compiled_with_models(ROOT / "tasks" / "wipe_table.task")

    def episode():
        from skilldsl.wiping.episode import EpisodeSpec, run_episode

        result = run_episode(EpisodeSpec("bench", seed=seed))
        return result.status, result.duration

    return episode


def peg_episode(seed: int = 0):
    """One trial of the peg-in-ring experiment (compiling included), warmed up like :func:`wipe_episode`."""
    import skilldsl.assembly.experiment  # noqa: F401

    compiled_with_models(ROOT / "tasks" / "peg_ring.task")

    def episode():
        from skilldsl.assembly.experiment import run_peg_ring_trials

        (trial,) = run_peg_ring_trials(trials=1, seed=seed, progress=False)
        return trial.status, trial.sim_time

    return episode


def timed_parts():
    """Wrap the episode's phases in the modules that own them: (owner, attribute, label)."""
    import skilldsl.sim.robot as robot_module
    from skilldsl.perception.aruco import MarkerDetector
    from skilldsl.sim.camera import WristCamera
    from skilldsl.sim.kinematics import ArmKinematics

    return [(robot_module, "plan_motion", "planning"), (ArmKinematics, "ik", "IK"),
            (WristCamera, "capture_frames", "camera"),
            (MarkerDetector, "observe", "detection")]


def measure(episode) -> dict:
    """(a) then (b) for one episode."""
    parts = timed_parts()
    originals = [getattr(owner, name) for owner, name, _ in parts]
    seconds: dict[str, float] = defaultdict(float)
    for owner, name, label in parts:
        setattr(owner, name, _timed(getattr(owner, name), seconds, label))
    try:
        with PhysicsLog() as log:
            start, cpu = time.perf_counter(), time.process_time()
            status, simulated = episode()
            wall, cpu = time.perf_counter() - start, time.process_time() - cpu
    finally:
        for (owner, name, _), original in zip(parts, originals, strict=True):
            setattr(owner, name, original)
    floor = replay(log)
    if log.final_states.get(floor["source"]) != floor["state"]:
        raise RuntimeError("the physics-only replay did not end where the episode ended")
    return {"status": status, "simulated": simulated, "wall": wall, "cpu": cpu, **log.seconds, **seconds,
            "floor": floor}


def _timed(function, seconds, label):
    def timed(*args, **kwargs):
        start = time.perf_counter()
        try:
            return function(*args, **kwargs)
        finally:
            seconds[label] += time.perf_counter() - start

    return timed


def median_row(runs: list[dict]) -> dict:
    row = {"status": runs[0]["status"], "simulated": runs[0]["simulated"], "steps": runs[0]["floor"]["steps"]}
    for key in ("wall", "cpu", "physics", "camera", "render", "detection", "planning", "IK", "urdf loading"):
        row[key] = statistics.median(r.get(key, 0.0) for r in runs)
    for key in ("wall", "cpu", "physics", "commands", "set-up"):
        row[f"floor {key}"] = statistics.median(r["floor"].get(key, 0.0) for r in runs)
    row["ratio"] = statistics.median(r["wall"] / r["floor"]["wall"] for r in runs)
    row["cpu ratio"] = statistics.median(r["cpu"] / r["floor"]["cpu"] for r in runs)
    return row


COLUMNS = ("episode", "status", "simulated", "steps", "wall", "physics", "camera", "render", "detection", "planning",
           "IK", "urdf loading", "other", "floor wall", "floor physics", "floor commands", "floor set-up", "ratio",
           "cpu ratio", "x real time")


def print_row(name: str, row: dict) -> None:
    inner = row["camera"] + row["detection"] + row["planning"] + row["urdf loading"]
    row = {**row, "episode": name, "other": row["wall"] - row["physics"] - inner,
           "x real time": row["simulated"] / row["wall"]}
    cells = [f"{row[c]:.2f}" if isinstance(row[c], float) else str(row[c]) for c in COLUMNS]
    print("| " + " | ".join(cells) + " |", flush=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cells", nargs="+", choices=("pour", "wipe", "peg"), default=["pour", "wipe", "peg"])
    parser.add_argument("--scenarios", nargs="+", type=int, choices=(1, 2, 3, 4), default=[1, 2, 3, 4])
    parser.add_argument("--repeat", type=int, default=1, help="runs of each episode (medians are printed)")
    parser.add_argument("--tick-hz", type=float, default=DEFAULT_TICK_HZ,
                        help="the rate the POUR_DRINK tree is ticked at, in robot time (the robot's own monitors "
                             "keep their rate)")
    args = parser.parse_args()
    episodes = []
    if "pour" in args.cells:
        episodes += [(f"pour scenario {s}", pour_episode(s, args.tick_hz)) for s in args.scenarios]
    if "wipe" in args.cells:
        episodes.append(("wipe seed 0", wipe_episode(0)))
    if "peg" in args.cells:
        episodes.append(("peg-in-ring trial 0", peg_episode(0)))
    print(f"load average {' '.join(f'{v:.1f}' for v in os.getloadavg())}, {os.cpu_count()} CPUs; times [s]; "
          "(a) = the episode, floor = (b), its physics replayed alone; camera includes render, planning includes IK;\n"
          "other = the tree, the control loop, sensing and set-up other than physics steps and URDF loading\n")
    print("| " + " | ".join(COLUMNS) + " |\n|" + "---|" * len(COLUMNS))
    rows = {}
    from skilldsl.evaluation.threads import one_thread

    with one_thread():      # as every campaign episode runs (BLAS, OpenCV and torch at one thread each)
        for name, episode in episodes:
            rows[name] = median_row([measure(episode) for _ in range(args.repeat)])
            print_row(name, rows[name])
    pour = [r for name, r in rows.items() if name.startswith("pour")]
    for label, chosen in (("wiping", "wipe"), ("peg-in-ring", "peg")):
        for name, row in rows.items():
            if name.startswith(chosen):
                print(f"ratio {label} episode/physics-only: {row['ratio']:.2f} (CPU time: {row['cpu ratio']:.2f})")
    headline = pour or list(rows.values())
    if pour:
        simulated, wall = sum(r["simulated"] for r in pour), sum(r["wall"] for r in pour)
        print(f"POUR_DRINK: {simulated:.1f} s simulated in {wall:.1f} s wall ({simulated / wall:.1f}x real time)")
    print(f"ratio in CPU time (less sensitive to a loaded machine): "
          f"{statistics.median(r['cpu ratio'] for r in headline):.2f}")
    print(f"ratio episode/physics-only: {statistics.median(r['ratio'] for r in headline):.2f}")

if __name__ == "__main__":
    main()
