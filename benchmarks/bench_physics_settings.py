"""What makes a physics step of the POUR_DRINK cell expensive: its logged physics replayed under other settings.

One POUR_DRINK episode (a study scenario) runs once with every world-changing PyBullet call logged
(:class:`bench_physics_floor.PhysicsLog`). The log is then replayed alone (:func:`bench_physics_floor.replay`)
as recorded and with one setting changed (solver iterations, solver settings, sleeping, fewer
particles, collision filters, the arm's collision shapes, the time step), in one process, the settings
interleaved within each repeat. The arm follows the same joint targets in every replay; only the physics
under it differs, so a replay's outcome is not the episode's (the real episode reacts to what it sees): this
measures cost. Prints per setting the median physics time per step [ms] (stepSimulation calls only), the
physics time per simulated second relative to the recorded settings, the particles the replay leaves in the
box and whether the replay ends in exactly the recorded state (a setting that does is outcome-identical on
this episode)::

    python benchmarks/bench_physics_settings.py [--scenario 1] [--repeat 3] [--settings NAME ...]

What a setting does to outcomes needs the real episode, which ``--episodes`` runs (the tree, perception and
all) on the study scenarios under the settings that exist at episode level, printing status, duration,
particles in the box and where PLACE left the cup::

    python benchmarks/bench_physics_settings.py --episodes "as shipped" "50 Hz" [--scenarios 1 2 3 4]
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import statistics
import sys
import time
from pathlib import Path

import pybullet

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_physics_floor import ROOT, PhysicsLog, compiled_with_models, created_bodies, pour_episode, world_state  # noqa: E402

from skilldsl.scenes.shapes import BoxShape  # noqa: E402

#: arm links that never come near the particles (base to link6; the flange and gripper links can)
ARM_LINKS_AWAY_FROM_PARTICLES = range(-1, 7)
#: the receiving box's inside, half x and half y [m], and the height [m] POUR's scoring counts (2 cm over the rim)
BOX_INNER_HALF = tuple(s / 2 - BoxShape().wall for s in BoxShape().size[:2])
BOX_RIM_Z = BoxShape().size[2] + 0.02


# -- the logged calls and edits of them ----------------------------------------------------------------------------
def stepped_calls(log: PhysicsLog) -> list[tuple]:
    """The calls of the stepped client (the only ones a replay runs)."""
    source = log.stepping_client()
    return [c for c in log.calls if c[2].get("physicsClientId", 0) == source]


def particle_ids(calls) -> list[int]:
    """Bodies of the batch createMultiBody (the particles; none if it is not there)."""
    for name, _, kwargs, result in calls:
        if name == "createMultiBody" and "batchPositions" in kwargs:
            return list(result)
    return []


def engine_parameters(**settings):
    """Add ``settings`` to the world's setPhysicsEngineParameter call."""
    def edit(calls):
        return [(n, a, {**k, **settings} if n == "setPhysicsEngineParameter" else k, r) for n, a, k, r in calls]
    return edit


def after_scene(extra):
    """Insert the calls ``extra(calls)`` just before the first physics step (the scene is built by then)."""
    def edit(calls):
        first = next(i for i, c in enumerate(calls) if c[0] == "stepSimulation")
        return calls[:first] + extra(calls) + calls[first:]
    return edit


def sleeping(calls):
    """Let the particles and the containers fall asleep when at rest."""
    bodies = particle_ids(calls) + [r for n, a, k, r in calls if n == "createMultiBody" and k.get(
        "useMaximalCoordinates") and "batchPositions" not in k]
    client = calls[0][2].get("physicsClientId", 0)
    return [("changeDynamics", (b, -1), {"activationState": pybullet.ACTIVATION_STATE_ENABLE_SLEEPING,
                                         "physicsClientId": client}, None) for b in bodies]


def filter_arm_particles(calls):
    """No collision checks between the particles and the arm links that never reach them."""
    arm = next(r for n, a, k, r in calls if n == "loadURDF")
    client = calls[0][2].get("physicsClientId", 0)
    return [("setCollisionFilterPair", (arm, particle, link, -1, 0), {"physicsClientId": client}, None)
            for particle in particle_ids(calls) for link in ARM_LINKS_AWAY_FROM_PARTICLES]


def filter_arm_particles_all(calls):
    """No collision checks between the particles and any arm link (the gripper's included)."""
    arm = next(r for n, a, k, r in calls if n == "loadURDF")
    client = calls[0][2].get("physicsClientId", 0)
    links = range(-1, 1 + max(a[1] for n, a, k, r in calls if n == "resetJointState" and a[0] == arm))
    return [("setCollisionFilterPair", (arm, particle, link, -1, 0), {"physicsClientId": client}, None)
            for particle in particle_ids(calls) for link in links]


def filter_arm_static(calls):
    """No collision checks between the arm links that never reach them and the table, the box, the particles."""
    arm = next(r for n, a, k, r in calls if n == "loadURDF")
    client = calls[0][2].get("physicsClientId", 0)
    fixed = [r for n, a, k, r in calls if n == "createMultiBody" and len(a) >= 2 and a[0] == 0.0 and a[1] >= 0]
    return [("setCollisionFilterPair", (arm, other, link, -1, 0), {"physicsClientId": client}, None)
            for other in fixed + particle_ids(calls) for link in ARM_LINKS_AWAY_FROM_PARTICLES]


#: the xArm6's gripper: its base link (the F/T joint's child) and the knuckles and fingers
GRIPPER_BASE_LINK, FINGER_LINKS = (7,), range(8, 14)


def filter_gripper(links, particles: bool = True, objects: bool = False):
    """No collision checks between the gripper ``links`` and the particles and/or the movable objects (the cup):
    bounds on what each part of the gripper costs (the objects' filter changes grasps)."""
    def extra(calls):
        arm = next(r for n, a, k, r in calls if n == "loadURDF")
        client = calls[0][2].get("physicsClientId", 0)
        movable = [r for n, a, k, r in calls if n == "createMultiBody" and "batchPositions" not in k
                   and len(a) >= 1 and a[0] > 0.0]
        others = (particle_ids(calls) if particles else []) + (movable if objects else [])
        return [("setCollisionFilterPair", (arm, other, link, -1, 0), {"physicsClientId": client}, None)
                for other in others for link in links]
    return after_scene(extra)


def particle_dynamics(**settings):
    """``changeDynamics(settings)`` on every particle once the scene is built."""
    def extra(calls):
        client = calls[0][2].get("physicsClientId", 0)
        return [("changeDynamics", (b, -1), {**settings, "physicsClientId": client}, None) for b in particle_ids(calls)]
    return after_scene(extra)


def container_dynamics(**settings):
    """``changeDynamics(settings)`` on the movable objects (the cup) once the scene is built."""
    def extra(calls):
        client = calls[0][2].get("physicsClientId", 0)
        movable = [r for n, a, k, r in calls if n == "createMultiBody" and "batchPositions" not in k
                   and len(a) >= 1 and a[0] > 0.0]
        return [("changeDynamics", (b, -1), {**settings, "physicsClientId": client}, None) for b in movable]
    return after_scene(extra)


def filter_particle_pairs(calls):
    """No collisions between particles (a bound: what particle-particle contacts cost)."""
    particles = particle_ids(calls)
    client = calls[0][2].get("physicsClientId", 0)
    return [("setCollisionFilterPair", (a, b, -1, -1, 0), {"physicsClientId": client}, None)
            for i, a in enumerate(particles) for b in particles[i + 1:]]


def box_cup_floor(calls):
    """The cup's floor disc as a box inside the disc (collision only): sphere-box is a special case in Bullet,
    sphere-cylinder goes through GJK."""
    out = []
    for n, a, k, r in calls:
        if n == "createCollisionShapeArray" and pybullet.GEOM_CYLINDER in k.get("shapeTypes", ()):
            i = k["shapeTypes"].index(pybullet.GEOM_CYLINDER)
            side = k["radii"][i] / 2 ** 0.5
            types, half = list(k["shapeTypes"]), list(k["halfExtents"])
            types[i], half[i] = pybullet.GEOM_BOX, (side, side, k["lengths"][i] / 2)
            k = {**k, "shapeTypes": types, "halfExtents": half}
        out.append((n, a, k, r))
    return out


def combined(*edits):
    def edit(calls):
        for one in edits:
            calls = one(calls)
        return calls
    return edit


def arm_flags(flags: int):
    """Load the arm URDF with ``flags``."""
    def edit(calls):
        return [(n, a, {**k, "flags": flags} if n == "loadURDF" else k, r) for n, a, k, r in calls]
    return edit


def fewer_particles(count: int):
    """Only the first ``count`` particles: later bodies' ids move down, calls on the dropped ones go."""
    def edit(calls):
        particles = particle_ids(calls)
        dropped, shift = set(particles[count:]), len(particles) - count
        out = []
        for n, a, k, r in calls:
            if n == "createMultiBody" and "batchPositions" in k:
                if count:
                    out.append((n, a, {**k, "batchPositions": k["batchPositions"][:count]}, tuple(particles[:count])))
                continue
            if n in ("changeDynamics", "changeVisualShape", "resetBasePositionAndOrientation", "resetBaseVelocity"):
                if a[0] in dropped:
                    continue
                if a[0] > particles[-1]:
                    a = (a[0] - shift, *a[1:])
            if n in ("createMultiBody", "loadURDF") and isinstance(r, int) and r > particles[-1]:
                r -= shift
            out.append((n, a, k, r))
        return out
    return edit


def time_step(seconds: float, every: int):
    """Physics steps of ``seconds``, keeping every ``every``-th step of the log (the commands between stay)."""
    def edit(calls):
        out, steps = [], 0
        for n, a, k, r in calls:
            if n == "setTimeStep":
                a = (seconds,)
            if n == "stepSimulation":
                steps += 1
                if steps % every:
                    continue
            out.append((n, a, k, r))
        return out
    return edit


#: (contactBreakingThreshold is left out: it is a process-wide global in Bullet, so in one process it would change
#: every client's physics, the recorded settings' too)
SETTINGS = {
    "as recorded": lambda calls: calls,
    "5 solver iterations": engine_parameters(numSolverIterations=5),
    "7 solver iterations": engine_parameters(numSolverIterations=7),
    "20 solver iterations": engine_parameters(numSolverIterations=20),
    "solver residual 1e-4": engine_parameters(solverResidualThreshold=1e-4),
    "no cone friction": engine_parameters(enableConeFriction=0),
    "overlapping pairs unsorted": engine_parameters(deterministicOverlappingPairs=0),
    # (no CCD setting: the particles' swept-sphere radius never switched CCD on and is gone, see sim.objects)
    "particles and cup sleep": after_scene(sleeping),
    "particles ignore arm links 0-6": after_scene(filter_arm_particles),
    "particles ignore the whole arm": after_scene(filter_arm_particles_all),
    "arm links 0-6 ignore table, box, particles": after_scene(filter_arm_static),
    "particles ignore the gripper base": filter_gripper(GRIPPER_BASE_LINK),
    "particles ignore the fingers": filter_gripper(FINGER_LINKS),
    "the cup ignores the gripper base (bound)": filter_gripper(GRIPPER_BASE_LINK, particles=False, objects=True),
    "the cup ignores the fingers (bound)": filter_gripper(FINGER_LINKS, particles=False, objects=True),
    "cup floor a box": box_cup_floor,
    "particles ignore each other (bound)": after_scene(filter_particle_pairs),
    "12 particles": fewer_particles(12),
    "no particles": fewer_particles(0),
    "arm without collision shapes (bound)": arm_flags(pybullet.URDF_IGNORE_COLLISION_SHAPES),
    "50 Hz, same targets": time_step(0.02, 2),
    "particles without rolling friction": particle_dynamics(rollingFriction=0.0),
    "cup without rolling and spinning friction": container_dynamics(rollingFriction=0.0, spinningFriction=0.0),
    "no rolling friction anywhere": combined(particle_dynamics(rollingFriction=0.0),
                                             container_dynamics(rollingFriction=0.0, spinningFriction=0.0)),
    "7 iterations, sleeping": combined(engine_parameters(numSolverIterations=7), after_scene(sleeping)),
}


def particles_in_box(calls, state) -> int:
    """Particles that end inside the receiving box's walls, below its rim (from the replay's final state)."""
    created = [r for n, a, k, r in calls if n in ("loadURDF", "createMultiBody")]
    bodies = [b for r in created for b in (r if isinstance(r, tuple) else (r,))]
    position = dict(zip(bodies, iter_positions(bodies, state), strict=True))
    # the box: the last fixed body created with positional arguments (mass, collision, visual, position, quaternion)
    box_at, box_quaternion = [a[3:] for n, a, k, r in calls if n == "createMultiBody" and len(a) == 5
                              and a[0] == 0.0][-1]
    to_box = pybullet.invertTransform(box_at, box_quaternion)
    inside = 0
    for particle in particle_ids(calls):
        x, y, z = pybullet.multiplyTransforms(*to_box, position[particle], (0, 0, 0, 1))[0]
        inside += abs(x) < BOX_INNER_HALF[0] and abs(y) < BOX_INNER_HALF[1] and z < BOX_RIM_Z
    return inside


def iter_positions(bodies, state):
    """Base positions of ``bodies`` from a world_state list (pose, velocity, joints only for jointed bodies)."""
    index = 0
    for _ in bodies:
        yield state[index][0]
        index += 2
        if index < len(state) and isinstance(state[index], list):
            index += 1


def measure(base_calls, names, repeat: int, slices: int) -> dict:
    """``repeat`` rounds of :func:`replay_side_by_side` over every setting."""
    rows = {name: [] for name in names}
    for _ in range(repeat):
        variants = {name: SETTINGS[name](base_calls) for name in names}
        for name, floor in replay_side_by_side(variants, slices).items():
            calls = variants[name]
            rows[name].append({**floor, "in box": particles_in_box(calls, floor["state"]),
                               "simulated": floor["steps"] * simulated_step(calls)})
    return rows


def replay_side_by_side(variants: dict[str, list], slices: int) -> dict[str, dict]:
    """Each setting's calls replayed in its own DIRECT client, all advanced together: the simulated episode is
    cut into ``slices`` spans and each span is replayed under every setting in turn (the order rotating), so a
    change in the machine's load falls on all settings alike. Physics time, steps and final state of each."""
    from skilldsl.sim.world import quiet_stderr

    clients = {name: pybullet.connect(pybullet.DIRECT) for name in variants}
    spans = {name: _spans(calls, slices) for name, calls in variants.items()}
    physics = dict.fromkeys(variants, 0.0)
    try:
        with quiet_stderr():
            for index in range(slices):
                order = list(variants)[index % len(variants):] + list(variants)[:index % len(variants)]
                for name in order:
                    physics[name] += _run(spans[name][index], clients[name])
        results = {}
        for name, calls in variants.items():
            source = calls[0][2].get("physicsClientId", 0)
            results[name] = {"physics": physics[name], "steps": sum(c[0] == "stepSimulation" for c in calls),
                             "state": world_state(clients[name], created_bodies(calls, source))}
        return results
    finally:
        for client in clients.values():
            pybullet.disconnect(physicsClientId=client)


def _spans(calls, slices: int) -> list[list]:
    """``calls`` cut after every len(steps) / slices physics steps (the scene set-up goes with the first)."""
    steps = sum(c[0] == "stepSimulation" for c in calls)
    spans, span, done = [], [], 0
    for call in calls:
        span.append(call)
        if call[0] == "stepSimulation":
            done += 1
            if done * slices >= (len(spans) + 1) * steps:
                spans.append(span)
                span = []
    spans[-1] += span
    return spans


def _run(calls, client: int) -> float:
    """Make ``calls`` in ``client``; returns the seconds spent in physics steps."""
    seconds = 0.0
    for name, args, kwargs, expected in calls:
        begin = time.perf_counter()
        result = getattr(pybullet, name)(*args, **{**kwargs, "physicsClientId": client})
        if name == "stepSimulation":
            seconds += time.perf_counter() - begin
        elif name.startswith(("create", "load")) and result != expected:
            raise RuntimeError(f"replay diverged: {name} gave {result}, the log {expected}")
    return seconds


def simulated_step(calls) -> float:
    return next(a[0] for n, a, k, r in calls if n == "setTimeStep")


# -- real episodes under a setting --------------------------------------------------------------------------------
def _fewer_particles_scene(spec, count: int):
    objects = tuple(dataclasses.replace(o, particles=min(o.particles, count)) for o in spec.objects)
    return dataclasses.replace(spec, objects=objects)


#: settings a real episode can run with: (robot configuration changes, scene change)
#: the cell's physics before issue 29 (what each of its changes undoes)
BEFORE_ISSUE_29 = {"solver_iterations": 10, "joint_iterations": 1, "rolling_friction": True,
                   "welded_finger_contacts": True, "camera_width": 640, "camera_height": 480, "objects_sleep": False}
EPISODE_SETTINGS = {
    "as shipped": ({}, None),
    "before issue 29": (BEFORE_ISSUE_29, None),
    "10 solver iterations": ({"solver_iterations": 10}, None),
    "7 solver iterations": ({"solver_iterations": 7}, None),
    "5 solver iterations": ({"solver_iterations": 5}, None),
    "1 joint iteration": ({"joint_iterations": 1}, None),
    "rolling friction": ({"rolling_friction": True}, None),
    "welded finger contacts": ({"welded_finger_contacts": True}, None),
    "640x480 camera": ({"camera_width": 640, "camera_height": 480}, None),
    "480x360 camera": ({"camera_width": 480, "camera_height": 360}, None),
    "objects awake, 480x360 camera": ({"objects_sleep": False, "camera_width": 480, "camera_height": 360}, None),
    "50 Hz": ({"time_step": 0.02}, None),
    "12 particles": ({}, lambda spec: _fewer_particles_scene(spec, 12)),
    "objects awake": ({"objects_sleep": False}, None),
}


def run_episodes(names, scenarios) -> None:
    """The real POUR_DRINK episode on each study scenario under each setting: outcome and wall time."""
    from skilldsl.api import run_task
    from skilldsl.sim import PyBulletRobot
    from skilldsl.sim.robot import RobotConfig
    from skilldsl.sim.scene import study_scenarios
    from skilldsl.sim.scoring import fraction_in_box, object_pose

    compiled = compiled_with_models(ROOT / "tasks" / "pour_drink.task")
    print("| setting | scenario | status | duration [s] | particles in box | cup after PLACE, x y from the box "
          "centre [mm] | wall [s] | CPU [s] | physics CPU [s] |\n|---|---|---|---|---|---|---|---|---|")
    for scenario in scenarios:
        for name in names:
            config, scene_change = EPISODE_SETTINGS[name]
            spec = study_scenarios()[scenario - 1]
            spec = scene_change(spec) if scene_change else spec
            robot = PyBulletRobot(spec, seed=scenario, config=RobotConfig(**config))
            after_place = {}

            def listener(outcome, robot=robot, after_place=after_place):
                if "place" in outcome.node.lower() and not after_place:
                    cup = object_pose(robot, "container").position
                    box = object_pose(robot, "drop_box").position
                    after_place["xy"] = 1000 * (cup[:2] - box[:2])

            physics = _cpu_timed(robot.world)
            try:
                start, cpu = time.perf_counter(), time.process_time()
                result = run_task(compiled, robot=robot, seed=scenario, listener=listener)
                wall, cpu = time.perf_counter() - start, time.process_time() - cpu
                poured = fraction_in_box(robot, "drop_box") * len(robot.scene.particles())
            finally:
                robot.close()
            xy = after_place.get("xy")
            where = f"{xy[0]:.1f} {xy[1]:.1f}" if xy is not None else "-"
            print(f"| {name} | {scenario} | {result.status} | {result.duration:.2f} | {poured:.0f} | {where} | "
                  f"{wall:.1f} | {cpu:.2f} | {physics[0]:.2f} |", flush=True)


def _cpu_timed(world) -> list[float]:
    """Process CPU seconds spent in ``world``'s physics steps from now on (the steadier figure on a loaded
    machine), accumulated in the returned one-element list."""
    spent, step = [0.0], world.step

    def timed(n: int = 1) -> None:
        start = time.process_time()
        step(n)
        spent[0] += time.process_time() - start

    world.step = timed
    return spent


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", type=int, choices=(1, 2, 3, 4), default=1)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--slices", type=int, default=100, help="spans each setting's replay is cut into")
    parser.add_argument("--settings", nargs="+", choices=list(SETTINGS), default=list(SETTINGS))
    parser.add_argument("--episodes", nargs="+", choices=list(EPISODE_SETTINGS),
                        help="instead: run the real episode on --scenarios under these settings")
    parser.add_argument("--scenarios", nargs="+", type=int, choices=(1, 2, 3, 4), default=[1, 2, 3, 4])
    args = parser.parse_args()
    if args.episodes:
        run_episodes(args.episodes, args.scenarios)
        return
    names = ["as recorded"] + [n for n in args.settings if n != "as recorded"]
    log = PhysicsLog()
    with log:
        status, simulated = pour_episode(args.scenario)()
    calls = stepped_calls(log)
    print(f"POUR_DRINK scenario {args.scenario}: {status}, {simulated:.2f} s simulated; load average "
          f"{' '.join(f'{v:.1f}' for v in os.getloadavg())}, {os.cpu_count()} CPUs; medians of {args.repeat} "
          f"rounds of side-by-side replays in {args.slices} slices\n")
    rows = measure(calls, names, args.repeat, args.slices)
    recorded = rows["as recorded"][0]["state"]
    if recorded != log.final_states[log.stepping_client()]:
        raise RuntimeError("the replay as recorded did not end where the episode ended")
    base = statistics.median(r["physics"] / r["simulated"] for r in rows["as recorded"])
    print("| setting | steps | ms/step | physics s per simulated s | ratio to as recorded | replay: particles in box "
          "| replay ends in the recorded state |")
    print("|---|---|---|---|---|---|---|")
    for name in names:
        runs = rows[name]
        per_step = statistics.median(1000 * r["physics"] / r["steps"] for r in runs)
        per_second = statistics.median(r["physics"] / r["simulated"] for r in runs)
        print(f"| {name} | {runs[0]['steps']} | {per_step:.3f} | {per_second:.4f} | {per_second / base:.2f} | "
              f"{runs[0]['in box']} | {'yes' if runs[0]['state'] == recorded else 'no'} |", flush=True)


if __name__ == "__main__":
    main()
