"""``skilldsl check --plan``: every motion of a task, generated and checked on a scene before anything moves.

:func:`plan_task` compiles the task for the arm and runs its tree as a dry run on a
:class:`~skilldsl.planning.dry_run.PlanningRobot` in the scene: the tags lie where the scene puts them, so each
skill call's goal is evaluated on the scene's tag poses; each encoder generates its motion from where the
robot is at that point of the run (the robot's start, then wherever the motions before put it); and every
motion goes through the simulated cell's own checks -- reach and joint limits by its inverse kinematics, joint
and TCP speeds, the workspace -- and the collision world of the table and the scene's objects. What would be
refused or would collide becomes a warning at the call, in the call's words::

    tasks/pour_drink.task:41:9: warning: skill place with rdmp: the path leaves the arm's reach 1.4 s in
    (TCP [0.461, -0.016, 0.526] m: within the joint limits no closer than 12.0 mm / 0.3 deg)

The dry run takes the branches a kinematic robot takes (every tag seen, every grasp centred and upright). A
motion leaf it does not reach (a fallback's recovery) is planned from where the robot was when the fallback
began. A call whose goal reads run-time values (the blackboard, the TCP, what the wrist camera sees) is
planned with the dry run's values and says so. A skill whose model is not trained is not planned (planning
never trains).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import py_trees

from skilldsl.errors import UserError
from skilldsl.lang import ast
from skilldsl.lang.errors import Diagnostic
from skilldsl.nodes import MotionLeaf, SkillAction
from skilldsl.nodes.primitives import SetBlackboard
from skilldsl.planning.dry_run import DRY_RUN_PERIOD, Finding, PlanningRobot

#: robot-time limit of the dry run [s]
MAX_DRY_RUN_TIME = 900.0
#: functions whose value comes from the robot or its sensors at run time, not from the scene
RUN_TIME_FUNCTIONS = frozenset({"tcp", "force", "torque", "holding", "held_tilt", "held_offset", "contact",
                                "particles_in", "tilt", "marker_visible", "force_above"})


@dataclass
class PlanReport:
    """What :func:`plan_task` found: ``warnings`` (located diagnostics), the motions it checked, the skill
    calls it could not plan and why (``skipped``), and the scene it planned on."""

    scene: str
    warnings: list[Diagnostic] = field(default_factory=list)
    motions: int = 0
    skipped: list[Diagnostic] = field(default_factory=list)

    def summary(self) -> str:
        problems = len(self.warnings)
        return (f"planned {self.motions} motion{'s' if self.motions != 1 else ''} on scene {self.scene}: "
                f"{problems} warning{'s' if problems != 1 else ''}")


def plan_task(task: ast.Task, scene: Any = None, arm: Any = None, params: dict | None = None) -> PlanReport:
    """Plan every motion of the loaded ``task`` on ``scene`` (anything ``skilldsl run --scene`` takes; None:
    the task's default scene) for ``arm`` (a shipped robot or a robot file; None: the xArm6)."""
    from skilldsl.api import compile as compile_task
    from skilldsl.runtime.loop import run
    from skilldsl.scenes.load import default_scene, load_scene
    from skilldsl.sim.description import load_robot

    description = load_robot(arm)
    spec = load_scene(scene) if scene is not None else default_scene(task)
    compiled = compile_task(task, params, arm=description)
    report = PlanReport(scene=spec.name or str(scene or "default"))
    untrained = {name for name, binding in compiled.skills.items() if binding.needs_training()}
    for declaration in task.skills:
        if declaration.name in untrained:
            binding = compiled.skills[declaration.name]
            report.skipped.append(Diagnostic(
                f"skill {declaration.name} with {binding.encoder_name} is not planned: its model is not trained "
                f"(skilldsl train {binding.folder} --encoder {binding.encoder_name})", declaration.span, "warning"))
    leaves = [node for node in compiled.root.iterate() if isinstance(node, MotionLeaf)]
    for leaf in leaves:
        if isinstance(leaf, SkillAction) and leaf.binding.name in untrained:
            leaf.start_motion = _refuse_untrained(leaf)
    try:
        robot = PlanningRobot(spec, description)
    except ValueError as error:     # a scene the simulated cell cannot build (kinematic-only keys, a bare tag)
        raise UserError(f"cannot plan on scene {report.scene!r}: {error}") from None
    try:
        first_seen = _watch_first_ticks(compiled.root, robot)
        for leaf in leaves:
            _note_mover(leaf, robot)
        context = compiled.context(robot)
        run(compiled.root, context, tick_hz=1.0 / DRY_RUN_PERIOD, max_time=MAX_DRY_RUN_TIME)
        for leaf in leaves:
            if leaf.id not in first_seen and not _untrained(leaf, untrained):
                _plan_unreached(leaf, robot, first_seen)
        report.motions = robot.motions_checked
        report.warnings = _warnings(robot.findings, _calls(task), untrained)
    finally:
        robot.close()
    return report


def _untrained(leaf, untrained: set[str]) -> bool:
    return isinstance(leaf, SkillAction) and leaf.binding.name in untrained


def _refuse_untrained(leaf):
    def start_motion(env) -> None:
        raise UserError(f"skill {leaf.binding.name} is not trained")

    return start_motion


def _note_mover(leaf: MotionLeaf, robot: PlanningRobot) -> None:
    """The robot learns which leaf sends the motions it checks, and why a leaf could not start one (its goal
    needs a tag the scene does not have, a value of the wrong type)."""
    start_motion = leaf.start_motion

    def noted(env) -> None:
        robot.mover = leaf
        try:
            start_motion(env)
        except Exception as error:      # the leaf fails with it, as on the robot; the plan says so
            reason = error.message if isinstance(error, UserError) else str(error)
            robot.findings.append((leaf, Finding(f"cannot start: {reason}")))
            raise

    leaf.start_motion = noted


def _watch_first_ticks(root, robot: PlanningRobot) -> dict:
    """node id -> the robot's state when the node was first ticked (a branch not taken starts from there)."""
    first: dict = {}
    for node in root.iterate():
        node.tick = _first_tick(node, node.tick, robot, first)
    return first


def _first_tick(node, tick, robot: PlanningRobot, first: dict):
    def watched():
        if node.id not in first:
            first[node.id] = robot.state()
        yield from tick()

    return watched


def _plan_unreached(leaf: MotionLeaf, robot: PlanningRobot, first_seen: dict) -> None:
    """Start ``leaf``'s motion from where the robot was when its nearest reached ancestor began."""
    ancestor = leaf.parent
    while ancestor is not None and ancestor.id not in first_seen:
        ancestor = ancestor.parent
    if ancestor is None:
        return
    robot.restore(first_seen[ancestor.id])
    _write_before(leaf, ancestor)
    leaf.initialise()         # a leaf that cannot start reports it (see _note_mover)
    robot.stop()


def _write_before(leaf, ancestor) -> None:
    """Run the blackboard writes (``set``) that come before ``leaf`` in the sequences between it and its
    reached ``ancestor``, outermost first, so that a goal read from them is planned with their values."""
    chain, node = [], leaf
    while node is not ancestor:
        chain.append(node)
        node = node.parent
    for child in reversed(chain):
        parent = child.parent
        if not isinstance(parent, py_trees.composites.Sequence):
            continue
        for earlier in parent.children[:parent.children.index(child)]:
            if isinstance(earlier, SetBlackboard):
                earlier.update()


def _calls(task: ast.Task) -> dict[str, ast.SkillCall]:
    """Every skill call of the task (tree and subtrees), by the text of its span."""
    calls = {}
    for root in (task.tree, *(s.body for s in task.subtrees)):
        if root is None:
            continue
        for node in root.walk():
            if isinstance(node, ast.SkillCall) and node.span is not None:
                calls[str(node.span)] = node
    return calls


def _warnings(findings, calls: dict[str, ast.SkillCall], untrained: set[str]) -> list[Diagnostic]:
    """One located warning per leaf and problem, in the order found."""
    seen, warnings = set(), []
    for leaf, finding in findings:
        if leaf is None or _untrained(leaf, untrained):
            continue
        key = (leaf.id, finding.problem)
        if key in seen:
            continue
        seen.add(key)
        call = calls.get(leaf.source or "")
        note = _run_time_note(call)
        warnings.append(Diagnostic(f"{_who(leaf)}: {finding.describe()}{note}", _span(leaf.source), "warning"))
    return warnings


def _who(leaf: MotionLeaf) -> str:
    if isinstance(leaf, SkillAction):
        return f"skill {leaf.binding.name} with {leaf.binding.encoder_name}"
    return leaf.name


def _run_time_note(call: ast.SkillCall | None) -> str:
    """', planned with the dry run's bb.stood, held_offset()' when the call's goal or start reads run-time
    values (else '')."""
    if call is None:
        return ""
    names = []
    for expr in (call.goal, call.start):
        for node in (expr.walk() if expr is not None else ()):
            if isinstance(node, ast.Blackboard):
                names.append(f"bb.{node.name.removeprefix('bb.')}")
            elif isinstance(node, ast.Call) and node.function in RUN_TIME_FUNCTIONS:
                names.append(f"{node.function}()")
    names = list(dict.fromkeys(names))
    return f" (its goal reads run-time values, taken from the dry run: {', '.join(names)})" if names else ""


def _span(source: str | None) -> ast.Span | None:
    """The span of a leaf's ``path:line:col`` source."""
    if not source:
        return None
    path, line, column = source.rsplit(":", 2)
    return ast.Span(str(Path(path)), int(line), int(column))
