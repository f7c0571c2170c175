"""High-level task campaign (Table VI of the comparative study): TSR and SSR_PICK/PLACE/POUR per encoder.

Every encoder runs the whole task -- every skill with that encoder, as in the study -- on the study's four
scenarios (:func:`skilldsl.sim.scene.study_scenarios`) and on ``scenes`` random scenes
(:func:`~skilldsl.sim.scene.random_scene`), for the task and its robust (or plain) sibling side by side:
``tasks/pour_drink.task`` and ``tasks/pour_drink_robust.task`` (the sibling is found by adding or removing
``_robust`` in the file name, same folder and syntax).

A third scene set, *disturbed*, draws ``disturbed`` more random scenes and gives each one scripted disturbance
(:mod:`skilldsl.evaluation.disturbances`: the camera covered at the start, or the container moved while PICK
approaches it): the events the robust task's fallbacks are written for.

Every episode on a scene has the seed of that scene (:func:`episode_seed`, from its name and ``--seed``),
whatever the other scenes of the campaign: ``--disturbed 2`` runs the first two scenes of ``--disturbed 20``
exactly as the larger campaign does.

Per episode (ground truth, :mod:`skilldsl.evaluation.judge`): SSR_sigma counts an episode for skill sigma
when some run of sigma succeeded and so did every skill before it (:func:`study_ssr`); TSR counts it
when PICK, PLACE and POUR all succeeded and the arm never collided. As in the study, a skill that never ran
(an earlier one failed) counts as failed. The tree's own verdict is kept beside it (``tree_status``): a tree
that reports SUCCESS on a failed pour is a *false success*, reported separately.
"""

from __future__ import annotations

import hashlib
from collections import Counter
from pathlib import Path
from typing import Any

import numpy as np

from skilldsl.evaluation.campaign import Campaign, EpisodeSpec, Settings, Target
from skilldsl.evaluation.judge import SKILL_KINDS
from skilldsl.evaluation.progress import progress
from skilldsl.evaluation.rates import Rate
from skilldsl.evaluation.splits import scene_seed

DEFAULT_MAX_TIME = 300.0
ROBUST_SUFFIX = "_robust"
SCENE_SETS = ("study", "random", "disturbed")


def sibling(task_path: str | Path) -> Path | None:
    """The robust version of a plain task file, or the plain version of a robust one, if it exists."""
    path = Path(task_path)
    stem = path.stem[: -len(ROBUST_SUFFIX)] if path.stem.endswith(ROBUST_SUFFIX) else path.stem + ROBUST_SUFFIX
    other = path.with_name(stem + path.suffix)
    return other if other.is_file() else None


def variants(target: Target) -> list[tuple[str, Target]]:
    """(label, target) of the plain and robust task, plain first; the label is the task file's stem."""
    paths = [Path(target.task)]
    other = sibling(target.task)
    if other is not None:
        paths.append(other)
    paths.sort(key=lambda p: p.stem.endswith(ROBUST_SUFFIX))
    return [(p.stem, Target(str(p), target.skill, target.skill_folder)) for p in paths]


def build(target: Target, settings: Settings) -> list[EpisodeSpec]:
    """Episodes: variant x encoder x (four study scenarios + ``settings.scenes`` random scenes +
    ``settings.disturbed`` disturbed random scenes)."""
    from skilldsl.evaluation.disturbances import random_disturbance, spec_entry
    from skilldsl.sim.scene import random_scene, study_scenarios

    scenes = [("study", s, None) for s in study_scenarios()]
    scenes += [("random", random_scene(scene_seed(settings.split, "random", settings.seed, i)), None)
               for i in range(settings.scenes)]
    for i in range(settings.disturbed):
        seed = scene_seed(settings.split, "disturbed", settings.seed, i)
        scene = random_scene(seed)
        scenes.append(("disturbed", scene, spec_entry(random_disturbance(scene, seed))))
    specs = []
    for label, variant in variants(target):
        for encoder in settings.encoders:
            for scene_set, scene, disturbance in scenes:
                options = {"variant": label, "scene_set": scene_set, "scene_name": scene.name,
                           "disturbances": [disturbance] if disturbance else [],
                           "max_time": settings.max_time or DEFAULT_MAX_TIME, **variant.to_options()}
                specs.append(EpisodeSpec("task", variant.task, scene.to_dict(), encoder,
                                         episode_seed(settings.seed, scene.name), options))
    return specs


def episode_seed(base_seed: int, scene_name: str) -> int:
    """The seed of the episodes on scene ``scene_name``: a function of the scene's identity and the base seed
    only, not of the scene's place in the campaign, so that a small campaign (``--disturbed 2``) runs its
    scenes exactly as a large one does (every encoder and variant gets the same seed: paired comparison)."""
    digest = hashlib.sha256(f"{base_seed}/{scene_name}".encode()).digest()
    return int.from_bytes(digest[:4], "big") >> 1      # in [0, 2**31)


def episode(spec: dict[str, Any]) -> dict[str, Any]:
    """One run of the whole task with every skill on ``spec["encoder"]`` -> outcome dict."""
    from skilldsl.evaluation.episode import run_scored, with_encoders

    task = Target.from_spec(spec).load()
    task = with_encoders(task, {s.name: spec["encoder"] for s in task.skills})
    options = spec["options"]
    result = run_scored(task, spec["scene"], spec["seed"], max_time=options["max_time"],
                        disturbances=options.get("disturbances", []), record=options.get("record"),
                        arm=options.get("arm"))
    ssr = study_ssr(result["skill_success"])
    success = all(ssr.values()) and result["collisions"] == 0
    reason = "" if success else _failure_reason(ssr, result)
    return {"campaign": "task", "variant": spec["options"]["variant"], "encoder": spec["encoder"],
            "scene_set": spec["options"]["scene_set"], "scene_name": spec["options"]["scene_name"],
            "success": success, "ssr": ssr, "reason": reason,
            "false_success": result["tree_status"] == "SUCCESS" and not success, **result}


def _failure_reason(ssr: dict[str, bool], result: dict[str, Any]) -> str:
    """Why a failed episode failed: a skill's failure, or (every skill succeeded in the end) the collision."""
    if all(ssr.values()):
        return result["first_collision"]
    return result["first_failure"] or result["tree_reason"]


def study_ssr(skill_success: dict[str, bool]) -> dict[str, bool]:
    """SSR per skill kind as the study counts it (:func:`~skilldsl.evaluation.metrics.chained` over PICK,
    PLACE, POUR): a skill succeeded when some run of it succeeded *and* every skill before it did.

    >>> study_ssr({"pick": False, "place": True, "pour": True})
    {'pick': False, 'place': False, 'pour': False}
    """
    from skilldsl.evaluation.metrics import chained

    return chained({kind: skill_success.get(kind, False) for kind in SKILL_KINDS})


def summarise(outcomes: list[dict]) -> dict[str, Any]:
    """Per scene set, variant and encoder: TSR, SSR per skill, errors, false successes, reasons, timing."""
    groups: dict[str, dict[str, dict[str, list]]] = {}
    for o in outcomes:
        options = o["spec"]["options"]
        groups.setdefault(options["scene_set"], {}).setdefault(options["variant"], {}).setdefault(
            o["spec"]["encoder"], []).append(o)
    cells = {scene_set: {variant: {encoder: _cell(items) for encoder, items in by_encoder.items()}
                         for variant, by_encoder in by_variant.items()}
             for scene_set, by_variant in groups.items()}
    scenarios = {}
    for o in outcomes:
        options = o["spec"]["options"]
        if options["scene_set"] == "study":
            key = f"{options['variant']}/{o['spec']['encoder']}"
            scenarios.setdefault(options["scene_name"], {})[key] = progress(o)
    return {"campaign": "task", "cells": cells, "study_scenarios": scenarios}


def _cell(items: list[dict]) -> dict[str, Any]:
    ok = [o for o in items if o["status"] == "ok"]
    reasons = Counter(o["reason"] if o["status"] == "ok" else o["error"] for o in items
                      if o["status"] != "ok" or not o["success"])

    def mean(key):
        return round(float(np.mean([o[key] for o in ok])), 3) if ok else None

    speed = [o["sim_time"] / o["episode_wall_time"] for o in ok if o["episode_wall_time"] > 0]
    perception = [o["perception"] for o in ok if "position_mm_mean" in o.get("perception", {})]
    return {
        "total": len(items), "errors": len(items) - len(ok),
        "tsr": sum(o["success"] for o in ok),
        "ssr": {kind: sum(o["ssr"][kind] for o in ok) for kind in SKILL_KINDS},
        "false_success": sum(o["false_success"] for o in ok),
        "tree_success": sum(o["tree_status"] == "SUCCESS" for o in ok),
        "reasons": dict(reasons.most_common()),
        "sim_time_mean": mean("sim_time"), "wall_time_mean": mean("episode_wall_time"),
        "real_time_factor_mean": round(float(np.mean(speed)), 2) if speed else None,
        "perception_mm_mean": round(float(np.mean([p["position_mm_mean"] for p in perception])), 3)
        if perception else None,
        "perception_mm_max": round(float(np.max([p["position_mm_max"] for p in perception])), 3)
        if perception else None,
        "perception_deg_mean": round(float(np.mean([p["angle_deg_mean"] for p in perception])), 3)
        if perception else None,
        "perception_deg_max": round(float(np.max([p["angle_deg_max"] for p in perception])), 3)
        if perception else None,
    }


def rates(summary: dict) -> list[Rate]:
    """Table VI's cells: TSR, each skill's SSR and the false successes, per scene set, variant and encoder."""
    found = []
    for scene_set, by_variant in summary["cells"].items():
        for variant, by_encoder in by_variant.items():
            for encoder, cell in by_encoder.items():
                where = f"{scene_set}/{variant}/{encoder}"
                found.append(Rate(f"{where}/TSR", cell["tsr"], cell["total"]))
                found += [Rate(f"{where}/SSR_{kind.upper()}", cell["ssr"][kind], cell["total"])
                          for kind in SKILL_KINDS]
                found.append(Rate(f"{where}/false_success", cell["false_success"], cell["total"]))
    return found


def render(summary: dict) -> str:
    from skilldsl.evaluation.report import task_markdown

    return task_markdown(summary)


def plot(outcomes: list[dict], summary: dict, folder: Path) -> list[Path]:
    from skilldsl.evaluation.plots import task_plots

    return task_plots(outcomes, summary, folder)


def _applies(target: Target) -> bool:
    try:
        skills = {s.name for s in target.load().skills}
    except Exception:  # noqa: BLE001 - a target that does not load does not fit; the CLI reports it
        return False
    from skilldsl.evaluation.judge import skill_kind

    return {skill_kind(s) for s in skills} >= set(SKILL_KINDS)


CAMPAIGN = Campaign(
    "task", "TSR and SSR per encoder on the study's scenarios and random scenes, plain and robust task "
    "side by side (the study's Table VI)", build, episode, summarise, render, plot, _applies, rates=rates)
