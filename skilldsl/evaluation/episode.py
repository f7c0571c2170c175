"""One scored run of a task tree on the PyBullet cell: the building block of both campaigns.

:func:`run_scored` takes the episode (task, scene, arm, params, disturbances, seed) down the one run path
(:mod:`skilldsl.launch`), optionally moving the arm to a start pose first, and runs the task's tree (or a
replacement tree built from the task's own skill calls) -- goals from perception of rendered images -- while
the ``pick_place_pour`` scorer (:class:`~skilldsl.evaluation.judge.PickPlacePour`) scores each skill run from
ground truth; it returns a JSON-able dict.

Helpers here edit the task AST, never the files: :func:`with_encoders` swaps the encoder of each skill,
:func:`direct_skill_calls` finds the skill calls of the task's tree (outside subtrees), and
:func:`skill_sequence` makes a memory sequence of some of them.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from skilldsl.evaluation.judge import Judge
from skilldsl.geometry import Pose
from skilldsl.lang import ast

#: robot-time limit of one episode [s] unless the spec says otherwise
DEFAULT_EPISODE_MAX_TIME = 300.0


def with_encoders(task: ast.Task, encoders: dict[str, str]) -> ast.Task:
    """``task`` with the encoder of each skill named in ``encoders`` (skill name -> encoder) replaced.

    A skill whose encoder changes loses the task's hyperparameter overrides (they belong to the declared
    encoder); it trains with its skill.yaml's settings for the new encoder.
    """
    unknown = set(encoders) - {s.name for s in task.skills}
    if unknown:
        raise ValueError(f"task {task.name} declares no skill {sorted(unknown)}")

    def swap(skill: ast.Skill) -> ast.Skill:
        encoder = encoders.get(skill.name, skill.encoder)
        if encoder == skill.encoder:
            return skill
        return dataclasses.replace(skill, encoder=encoder, hyperparameters=())

    return dataclasses.replace(task, skills=tuple(swap(s) for s in task.skills))


def prepare_models(task: ast.Task, encoders, progress: bool | None = None) -> int:
    """Load or train, once and here, the model of every skill of ``task`` with its declared encoder and with
    each of ``encoders`` -- the bindings the episodes will compile -- so that parallel episodes only load
    them (and never race to write the same model file). Returns how many models were prepared."""
    import sys

    from tqdm import tqdm

    from skilldsl.api import compile as compile_task
    from skilldsl.nodes import SkillAction

    variants = [task] + [with_encoders(task, {s.name: e for s in task.skills}) for e in encoders]
    disable = (not sys.stderr.isatty()) if progress is None else not progress
    prepared = set()
    for variant in tqdm(variants, desc="models", unit="encoder", file=sys.stderr, disable=disable):
        for node in compile_task(variant).root.iterate():
            if isinstance(node, SkillAction):
                key = (node.binding.name, node.binding.encoder_name)
                if key not in prepared:
                    node.binding.encoder()
                    prepared.add(key)
    return len(prepared)


def with_skill_folder(task: ast.Task, skill: str, folder: str | Path) -> ast.Task:
    """``task`` with skill ``skill`` read from ``folder`` (absolute) instead of its declared path."""
    if task.skill(skill) is None:
        raise ValueError(f"task {task.name} declares no skill {skill!r}")
    skills = tuple(dataclasses.replace(s, path=str(Path(folder).resolve())) if s.name == skill else s
                   for s in task.skills)
    return dataclasses.replace(task, skills=skills)


def direct_skill_calls(task: ast.Task) -> dict[str, ast.SkillCall]:
    """The first call of each skill in the task's tree, outside subtree bodies, by skill name."""
    calls: dict[str, ast.SkillCall] = {}
    if task.tree is not None:
        for node in task.tree.walk():
            if isinstance(node, ast.SkillCall):
                calls.setdefault(node.skill, node)
    return calls


def skill_sequence(task: ast.Task, skills: list[str], name: str = "evaluation") -> ast.Task:
    """``task`` whose tree is a memory sequence of its own calls of ``skills`` (in that order)."""
    calls = direct_skill_calls(task)
    missing = [s for s in skills if s not in calls]
    if missing:
        raise ValueError(f"the tree of task {task.name} does not call {missing} directly (outside subtrees)")
    tree = ast.Sequence(children=tuple(calls[s] for s in skills), name=name, memory=True)
    return dataclasses.replace(task, tree=tree)


def move_to(robot, goal: Pose, duration: float, gripper: float) -> str:
    """Scripted minimum-jerk move of the TCP to ``goal`` (episode setup or scoring, not a skill under test);
    returns '' on arrival, else why not."""
    from skilldsl.robot import MotionRefused, MotionStatus
    from skilldsl.teaching.motion import via_point_motion

    trajectory = via_point_motion([robot.tcp_pose(), goal], duration, gripper=(gripper, gripper))
    try:
        robot.execute(trajectory)
    except MotionRefused as refusal:
        return f"refused: {refusal}"
    while robot.motion().status is MotionStatus.RUNNING:
        robot.advance(robot.control_period)
    state = robot.motion()
    return "" if state.status is MotionStatus.SUCCEEDED else state.message or state.status.value


def run_scored(task: ast.Task, scene: dict, seed: int, start: Pose | None = None,
               after: Callable[[Any, Judge], None] | None = None,
               max_time: float = DEFAULT_EPISODE_MAX_TIME, params: dict | None = None,
               disturbances: list = (), record: str | None = None, arm: str | None = None) -> dict[str, Any]:
    """Run ``task`` on the cell built from ``scene`` (a SceneSpec dict) with ``seed``; score it.

    ``start``: first move the TCP there (a scripted setup motion); ``after(robot, judge)`` runs once the
    tree has ended, before the final scoring (e.g. a scripted lift that checks a grasp); ``disturbances``:
    declared disturbances or the task campaign's spec entries (:func:`~skilldsl.evaluation.disturbances.declared`),
    applied after the setup; ``record``: a folder to record the tree's run into
    (:class:`~skilldsl.replay.RunRecorder`; it does not change the run); ``arm``: the robot file or shipped
    arm (default the xArm6). Returns the tree's status and reason, every skill run scored
    (:class:`~skilldsl.evaluation.judge.SkillRun` dicts), perception errors, robot time [s] and wall time [s].
    """
    from skilldsl.evaluation.disturbances import declared
    from skilldsl.launch.run import Episode, prepare
    from skilldsl.sim.scene import SceneSpec

    started = time.perf_counter()
    episode = Episode(task, scene=SceneSpec.from_dict(scene), arm=arm, params=params, seed=seed,
                      disturbances=tuple(declared(d) for d in disturbances), scorer="pick_place_pour")
    with prepare(episode) as run:
        robot = run.robot
        setup = move_to(robot, start, 2.0, 1.0) if start is not None else ""
        if setup:
            return _result("setup failed", f"could not reach the start pose: {setup}", None, robot, started)
        recorder = None
        if record is not None:
            from skilldsl.replay import RunRecorder

            recorder = RunRecorder(record)
        try:
            result = run.tick(max_time=max_time, trace=recorder and recorder.trace_path,
                              recorder=recorder and recorder.attach,
                              after=None if after is None else lambda robot, scorer: after(robot, scorer.judge))
        finally:
            if recorder is not None:
                recorder.close()
        return _result(result.status, result.reason, result.score.details, robot, started)


def _result(status: str, reason: str, scored: dict | None, robot, started: float) -> dict[str, Any]:
    scored = scored or {"runs": [], "skill_success": {}, "first_failure": reason, "collisions": 0,
                        "first_collision": "", "perception": {}}
    return {
        "tree_status": status,
        "tree_reason": reason,
        **scored,
        "sim_time": round(robot.time, 3),
        "episode_wall_time": round(time.perf_counter() - started, 3),
    }
