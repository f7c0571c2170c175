"""Generalisation campaign (Table V of the comparative study): each skill with each encoder from unseen start
and goal poses on the simulated cell.

A trial of skill ``S`` with encoder ``E`` (seed ``k``) is one episode on a fresh random scene
(:func:`skilldsl.sim.scene.random_scene`, container and box drawn anew, so the goals -- read from their tags
by perception -- are not those of any demonstration):

1. *setup*: the skills that precede ``S`` in the task's tree run first with the task's own encoders (PLACE
   needs the container in the hand, POUR needs it aligned with the box). For PICK, the arm first moves to a
   start pose drawn around the home pose (+-4 cm in x and y, +-3 cm in z, +-15 deg of yaw), so the start
   is unseen too;
2. ``S`` runs with ``E`` through the task's own skill call (its goal expression);
3. scoring (:mod:`skilldsl.evaluation.judge`): after PICK, a scripted 5 cm lift tests the grasp.

A trial whose setup fails (scored from ground truth), or in which the tags of the goal of ``S`` are not in
view (``S`` ends before generating any motion, whatever the encoder), says nothing about ``E``: it is counted
as *invalid* and left out of the success rate; the table shows how many there were. The trials of every encoder use the
same scenes and start poses (paired comparison).
"""

from __future__ import annotations

from collections import Counter
from pathlib import Path
from typing import Any

import numpy as np

from skilldsl.evaluation import splits
from skilldsl.evaluation.campaign import Campaign, EpisodeSpec, Settings, Target
from skilldsl.evaluation.judge import skill_kind
from skilldsl.evaluation.rates import Rate

START_RANGE_M = (0.04, 0.04, 0.03)
START_YAW_DEG = 15.0
LIFT_CHECK_M = 0.05
DEFAULT_MAX_TIME = 200.0


def scene_seed(settings: Settings, trial: int) -> int:
    """The seed of trial ``trial``'s scene (and start pose) in the settings' scene split."""
    return splits.scene_seed(settings.split, "generalisation", settings.seed, trial)


def build(target: Target, settings: Settings) -> list[EpisodeSpec]:
    """Trials of every directly called skill (or only the target's skill folder) x encoder."""
    from skilldsl.evaluation.episode import direct_skill_calls
    from skilldsl.sim.scene import random_scene

    task = target.load()
    order = list(direct_skill_calls(task))
    if not order:
        raise ValueError(f"task {task.name} calls no skill directly in its tree (outside subtrees); the "
                         "generalisation campaign needs one like tasks/pour_drink.task")
    tested = [target.skill] if target.skill else order
    declared = {s.name: s.encoder for s in task.skills}
    specs = []
    for skill in tested:
        setup = order[: order.index(skill)] if skill in order else []
        for encoder in settings.encoders:
            for trial in range(settings.trials):
                seed = scene_seed(settings, trial)
                rng = np.random.default_rng([seed, 3])
                options = {
                    "skill": skill, "trial": trial, "setup": setup,
                    "encoders": {**{s: declared[s] for s in setup}, skill: encoder},
                    "start_offset": [round(float(v), 4) for v in rng.uniform(-1, 1, 3) * START_RANGE_M],
                    "start_yaw_deg": round(float(rng.uniform(-START_YAW_DEG, START_YAW_DEG)), 2),
                    "max_time": settings.max_time or DEFAULT_MAX_TIME, **target.to_options(),
                }
                specs.append(EpisodeSpec("generalisation", str(target.task), random_scene(seed).to_dict(),
                                         encoder, seed, options))
    return specs


def episode(spec: dict[str, Any]) -> dict[str, Any]:
    """One generalisation trial (see the module docstring) -> outcome dict."""
    from skilldsl.evaluation.episode import move_to, run_scored

    options = spec["options"]
    skill, setup = options["skill"], list(options["setup"])
    task = trial_task(spec)
    kind = skill_kind(skill)
    start = None
    if not setup:
        start = _start_pose(options["start_offset"], options["start_yaw_deg"], options.get("arm"))

    def lift(robot, judge) -> None:
        if kind == "pick" and any(r.skill == skill and r.status == "SUCCESS" for r in judge.runs):
            move_to(robot, robot.tcp_pose().translated([0.0, 0.0, LIFT_CHECK_M], frame="world"), 1.5, 0.0)

    result = run_scored(task, spec["scene"], spec["seed"], start=start, after=lift, max_time=options["max_time"],
                        record=options.get("record"), arm=options.get("arm"))
    runs = result["runs"]
    valid = result["tree_status"] != "setup failed" and all(
        any(r["success"] for r in runs if r["skill"] == s) for s in setup)
    tested = [r for r in runs if r["skill"] == skill]
    unseen = _goal_not_seen(tested) if valid else ""
    valid = valid and not unseen
    success = valid and any(r["success"] for r in tested)
    if unseen:
        reason = f"goal not visible: {unseen}"
    elif not valid:
        reason = "setup: " + (result["first_failure"] or result["tree_reason"])
    elif success:
        reason = ""
    else:
        reason = next((r["reason"] for r in tested if not r["success"]), "") or result["tree_reason"] or \
            f"{skill} did not run"
    return {"campaign": "generalisation", "skill": skill, "encoder": spec["encoder"], "trial": options["trial"],
            "valid": valid, "success": success, "reason": reason, **result}


def trial_task(spec: dict[str, Any]):
    """The task a trial runs: its setup skills, then the skill it tests, each with the trial's encoder."""
    from skilldsl.evaluation.episode import skill_sequence, with_encoders

    options = spec["options"]
    encoders = {k: v for k, v in options["encoders"].items() if v is not None}
    return skill_sequence(with_encoders(Target.from_spec(spec).load(), encoders),
                          [*options["setup"], options["skill"]], name=f"generalise {options['skill']}")


def _goal_not_seen(runs: list[dict]) -> str:
    """The message when every run of the tested skill ended before generating a motion because a tag of its
    goal was not seen (the same for every encoder: it says nothing about the encoder), else ''."""
    if runs and all(r["trajectory"] is None and "not visible" in r["message"] for r in runs):
        return runs[0]["message"]
    return ""


def _start_pose(offset, yaw_deg: float, arm=None):
    """The home pose of the cell's arm (``arm``: a robot file or shipped name, default the xArm6) moved by
    ``offset`` [m] and turned ``yaw_deg`` about the vertical."""
    from skilldsl.sim.description import load_robot
    from skilldsl.sim.kinematics import ArmKinematics

    description = load_robot(arm)
    kinematics = ArmKinematics(description=description)     # its rest posture: the arm's home
    try:
        home = kinematics.fk(description.home_q)
    finally:
        kinematics.close()
    return home.translated(offset, frame="world").rotated([0.0, 0.0, 1.0], np.radians(yaw_deg), frame="world")


def summarise(outcomes: list[dict]) -> dict[str, Any]:
    """Per skill and encoder: successes, valid and invalid trials, errors, failure reasons, perception."""
    cells: dict[str, dict[str, dict]] = {}
    for o in outcomes:
        spec = o["spec"]
        skill, encoder = spec["options"]["skill"], spec["encoder"]
        cell = cells.setdefault(skill, {}).setdefault(encoder, {
            "success": 0, "valid": 0, "invalid": 0, "errors": 0, "reasons": Counter(),
            "sim_time": [], "wall_time": [], "perception_mm": [], "perception_deg": []})
        if o["status"] != "ok":
            cell["errors"] += 1
            cell["reasons"][o["error"]] += 1
            continue
        cell["sim_time"].append(o["sim_time"])
        cell["wall_time"].append(o["wall_time"])
        perception = o.get("perception", {})
        if "position_mm_mean" in perception:
            cell["perception_mm"].append(perception["position_mm_mean"])
            cell["perception_deg"].append(perception["angle_deg_mean"])
        if not o["valid"]:
            cell["invalid"] += 1
            cell["reasons"][o["reason"]] += 1
            continue
        cell["valid"] += 1
        cell["success"] += int(o["success"])
        if not o["success"]:
            cell["reasons"][o["reason"]] += 1
    for skill in cells.values():
        for encoder, cell in skill.items():
            skill[encoder] = _finish_cell(cell)
    return {"campaign": "generalisation", "cells": cells}


def _finish_cell(cell: dict) -> dict:
    def mean(values):
        return round(float(np.mean(values)), 3) if values else None

    return {"success": cell["success"], "valid": cell["valid"], "invalid": cell["invalid"], "errors": cell["errors"],
            "rate": round(cell["success"] / cell["valid"], 4) if cell["valid"] else None,
            "reasons": dict(cell["reasons"].most_common()), "sim_time_mean": mean(cell["sim_time"]),
            "wall_time_mean": mean(cell["wall_time"]), "perception_mm_mean": mean(cell["perception_mm"]),
            "perception_deg_mean": mean(cell["perception_deg"])}


def rates(summary: dict) -> list[Rate]:
    """Table V's cells: each skill's successes among its valid trials, per encoder."""
    return [Rate(f"{skill}/{encoder}", cell["success"], cell["valid"])
            for skill, by_encoder in summary["cells"].items() for encoder, cell in by_encoder.items()]


def render(summary: dict) -> str:
    from skilldsl.evaluation.report import generalisation_markdown

    return generalisation_markdown(summary)


def plot(outcomes: list[dict], summary: dict, folder: Path) -> list[Path]:
    from skilldsl.evaluation.plots import generalisation_plots

    return generalisation_plots(outcomes, summary, folder)


def calls_skills(target: Target) -> bool:
    """Whether the target's task calls skills directly in its tree (outside subtrees)."""
    from skilldsl.evaluation.episode import direct_skill_calls

    try:
        return bool(direct_skill_calls(target.load()))
    except Exception:  # noqa: BLE001 - a target that does not load does not fit; the CLI reports it
        return False


CAMPAIGN = Campaign(
    "generalisation", "each skill with each encoder from unseen start and goal poses (the study's Table V)",
    build, episode, summarise, render, plot, calls_skills, rates=rates)
