"""The ``scenes`` campaign: any task, on variants of its own scene, scored by the scorer its scene names.

A task's scene (the one beside it, ``scenes/<task>.yaml``: docs/scenes.md) says what success is (``scorer``) and
how far a person moves its objects between runs (``variation``). Each episode runs the whole task on one variant
(:func:`skilldsl.scenes.variation.varied`, drawn from a seed of the split: ``dev`` to tune, ``test`` to report)
down the one run path (:mod:`skilldsl.launch`), and the scorer gives the verdict. Every encoder runs the same
variants with the same seeds (a paired comparison). With a skill folder as the target (``skilldsl eval
skills/stack --task tasks/stack_cup.task``) only that skill's encoder changes; with the task, every skill's.
"""

from __future__ import annotations

from collections import Counter
from typing import Any

import numpy as np

from skilldsl.evaluation.campaign import Campaign, EpisodeSpec, Settings, Target
from skilldsl.evaluation.rates import Rate, fraction
from skilldsl.evaluation.splits import scene_seed

DEFAULT_MAX_TIME = 300.0
SCENE_SET = "variants"


def own_scene(target: Target):
    """The task's scene, which must name a scorer and say how its objects vary (ValueError otherwise)."""
    from skilldsl.scenes.load import default_scene

    task = target.load()
    scene = default_scene(task)
    if scene.scorer is None or not scene.variation:
        missing = " and ".join(what for what, there in (("no scorer", scene.scorer), ("no variation", scene.variation))
                               if not there)
        raise ValueError(f"the scene of task {task.name} ({scene.name}) has {missing}: the scenes campaign runs "
                         "a task on variants of its own scene file (scenes/<task>.yaml beside it), scored by the "
                         "scorer it names (docs/scenes.md)")
    return task, scene


def build(target: Target, settings: Settings) -> list[EpisodeSpec]:
    """Episodes: encoder x ``settings.scenes`` variants of the task's scene."""
    from skilldsl.scenes.variation import varied

    task, scene = own_scene(target)
    encoders = settings.encoders or ("declared",)
    specs = []
    for encoder in encoders:
        for index in range(settings.scenes):
            seed = scene_seed(settings.split, SCENE_SET, settings.seed, index)
            variant = varied(scene, seed)
            options = {"variant": index, "scene_name": variant.name, "skill": target.skill,
                       "max_time": settings.max_time or DEFAULT_MAX_TIME, **target.to_options()}
            specs.append(EpisodeSpec("scenes", target.task, variant.to_dict(), encoder, seed, options))
    return specs


def episode(spec: dict[str, Any]) -> dict[str, Any]:
    """One run of the whole task on its scene variant -> outcome dict (the scorer's verdict)."""
    import time

    from skilldsl.evaluation.episode import with_encoders
    from skilldsl.launch.run import Episode, run_episode
    from skilldsl.scenes.spec import SceneSpec

    options = spec["options"]
    task = Target.from_spec(spec).load()
    if spec["encoder"] != "declared":
        tested = [options["skill"]] if options.get("skill") else [s.name for s in task.skills]
        task = with_encoders(task, dict.fromkeys(tested, spec["encoder"]))
    started = time.perf_counter()
    result = run_episode(Episode(task, scene=SceneSpec.from_dict(spec["scene"]), seed=spec["seed"]),
                         max_time=options["max_time"])
    score = result.score
    success = bool(score is not None and score.success)
    return {"campaign": "scenes", "encoder": spec["encoder"], "scene_name": options["scene_name"],
            "success": success, "summary": score.summary if score is not None else "no scorer",
            "details": score.details if score is not None else {}, "tree_status": result.status,
            "tree_reason": result.reason, "false_success": result.status == "SUCCESS" and not success,
            "reason": "" if success else (result.reason if result.status != "SUCCESS" else score.summary),
            "sim_time": round(result.duration, 3), "episode_wall_time": round(time.perf_counter() - started, 3)}


def summarise(outcomes: list[dict]) -> dict[str, Any]:
    """Per encoder: successes, the tree's own verdict, false successes, errors, reasons, timing."""
    cells: dict[str, dict] = {}
    for encoder in dict.fromkeys(o["spec"]["encoder"] for o in outcomes):
        items = [o for o in outcomes if o["spec"]["encoder"] == encoder]
        ok = [o for o in items if o["status"] == "ok"]
        reasons = Counter(o["reason"] if o["status"] == "ok" else o["error"] for o in items
                          if o["status"] != "ok" or not o["success"])
        cells[encoder] = {"total": len(items), "errors": len(items) - len(ok),
                          "success": sum(o["success"] for o in ok),
                          "tree_success": sum(o["tree_status"] == "SUCCESS" for o in ok),
                          "false_success": sum(o["false_success"] for o in ok),
                          "reasons": dict(reasons.most_common()),
                          "sim_time_mean": round(float(np.mean([o["sim_time"] for o in ok])), 2) if ok else None,
                          "wall_time_mean": round(float(np.mean([o["episode_wall_time"] for o in ok])), 2)
                          if ok else None}
    scenes = {o["spec"]["options"]["scene_name"] for o in outcomes}
    return {"campaign": "scenes", "scenes": len(scenes), "cells": cells}


def rates(summary: dict) -> list[Rate]:
    return [r for encoder, cell in summary["cells"].items()
            for r in (Rate(f"{encoder}/success", cell["success"], cell["total"]),
                      Rate(f"{encoder}/false_success", cell["false_success"], cell["total"]))]


def render(summary: dict) -> str:
    from skilldsl.evaluation.report import table

    rows = [[encoder, fraction(cell["success"], cell["total"]), fraction(cell["tree_success"], cell["total"]),
             str(cell["false_success"]), str(cell["errors"]), f"{cell['sim_time_mean']} s",
             "; ".join(f"{n}x {r}" for r, n in list(cell["reasons"].items())[:3]) or "-"]
            for encoder, cell in summary["cells"].items()]
    head = (f"The task on {summary['scenes']} variants of its scene, scored by the scene's scorer (95% Wilson "
            "intervals):")
    return head + "\n\n" + table(["Encoder", "Success", "Tree said SUCCESS", "False successes", "Errors",
                                  "Robot time", "Failures"], rows)


def _applies(target: Target) -> bool:
    try:
        own_scene(target)
    except Exception:  # noqa: BLE001 - a target that does not load or has no such scene does not fit
        return False
    return True


CAMPAIGN = Campaign("scenes", "the task on variants of its own scene, scored by the scorer its scene names",
                    build, episode, summarise, render, None, _applies, exclusive=True, rates=rates)
