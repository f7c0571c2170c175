"""The ``reproduction`` campaign of ``skilldsl eval``: the study's Tables II-IV on the task's skills.

Each episode is one skill with one encoder: the skill's model (bound as the task binds it: its folder and,
for the declared encoder, the task's hyperparameters) regenerates every demonstration from its own start
and goal with its own duration (:func:`skilldsl.evaluation.skill_reproduction.reproduce`), and the table reports
the mean over demonstrations of RMSE_pos, RMSE_ori, Hausdorff distance and jerk, beside the study's numbers
(:data:`STUDY_TABLES`, Blengini et al., Tables II-IV, real xArm6 demonstrations).

No scene is involved. The RMSEs are given twice: samples paired by phase (``skilldsl reproduce``'s default)
and by time since the start (the study's eq. 11 taken literally). J is the integrated squared jerk of the
reproduction in m^2/s^5; the study prints J in m/s^3, so only the ranking of encoders compares, not the
values. Run it with ``skilldsl eval tasks/pour_drink.task --campaign reproduction``; ``--campaign all``
leaves it out (it is not an evaluation on the cell).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from skilldsl.evaluation.campaign import Campaign, EpisodeSpec, Settings, Target
from skilldsl.evaluation.generalisation import calls_skills

#: Tables II-IV of the study: per skill, metric -> (GCBC, DMP, GMM-GMR)
STUDY_TABLES = {
    "pick": {"rmse_pos": (0.5374, 0.0546, 0.0865), "rmse_ori": (47.11, 10.43, 9.86),
             "d_h": (0.6567, 0.0532, 0.0667), "jerk": (4443.21, 115.66, 1.92)},
    "place": {"rmse_pos": (0.0841, 0.0851, 0.0679), "rmse_ori": (6.74, 11.76, 6.69),
              "d_h": (0.0072, 0.1383, 0.0379), "jerk": (740.60, 1127.42, 0.95)},
    "pour": {"rmse_pos": (0.0026, 0.0030, 0.0292), "rmse_ori": (13.17, 6.95, 14.21),
             "d_h": (0.0009, 0.0048, 0.0421), "jerk": (9.34, 4.01, 0.59)},
}
STUDY_ENCODERS = ("gcbc", "dmp", "gmr")
STUDY_TABLE_NUMBER = {"pick": "II", "place": "III", "pour": "IV"}
#: (key, label) of each row: the RMSEs by phase and by time, then d_H and J
ROWS = (("rmse_pos", "RMSE_pos [m], by phase"), ("rmse_pos_time", "RMSE_pos [m], by time"),
        ("rmse_ori", "RMSE_ori [deg], by phase"), ("rmse_ori_time", "RMSE_ori [deg], by time"),
        ("d_h", "d_H [m]"), ("jerk", "J [m^2/s^5]"))
#: the study's row each of ours sits beside
STUDY_ROW = {"rmse_pos": "rmse_pos", "rmse_pos_time": "rmse_pos", "rmse_ori": "rmse_ori",
             "rmse_ori_time": "rmse_ori", "d_h": "d_h", "jerk": "jerk"}


def build(target: Target, settings: Settings) -> list[EpisodeSpec]:
    """One episode per directly called skill (or only the target's skill folder) and encoder."""
    from skilldsl.evaluation.episode import direct_skill_calls

    skills = [target.skill] if target.skill else list(direct_skill_calls(target.load()))
    if not skills:
        raise ValueError(f"task {target.task} calls no skill directly in its tree: nothing to reproduce")
    return [EpisodeSpec("reproduction", str(target.task), None, encoder, 0,
                        {"skill": skill, **target.to_options()})
            for skill in skills for encoder in settings.encoders]


def episode(spec: dict[str, Any]) -> dict[str, Any]:
    """Reproduce the demonstrations of one skill with one encoder -> the per-demonstration metrics."""
    from skilldsl.evaluation.metrics import jerk
    from skilldsl.evaluation.skill_reproduction import reproduce, reproduction_metrics

    skill, encoder = spec["options"]["skill"], spec["encoder"]
    binding = _binding(Target.from_spec(spec), skill, encoder)
    report = reproduce(binding.skill, [encoder], overrides={encoder: binding.hyperparameters or None})
    reproduction = report.encoders[0]
    per_demo = []
    for name, demo, generated, by_phase in zip(report.demo_names, report.demos, reproduction.trajectories,
                                               reproduction.metrics, strict=True):
        by_time = reproduction_metrics(demo, generated, "time")
        per_demo.append({"demo": name, **by_phase, "rmse_pos_time": by_time["rmse_pos"],
                         "rmse_ori_time": by_time["rmse_ori"]})
    return {"skill": skill, "encoder": encoder, "demos": per_demo,
            "demo_jerk": [jerk(d) for d in report.demos]}


def _binding(target: Target, skill: str, encoder: str):
    """The task's binding of ``skill`` with ``encoder`` (folder and hyperparameters as a run would use)."""
    from skilldsl.api import compile as compile_task
    from skilldsl.evaluation.episode import with_encoders
    from skilldsl.nodes import SkillAction

    task = with_encoders(target.load(), {skill: encoder})
    for node in compile_task(task).root.iterate():
        if isinstance(node, SkillAction) and node.binding.name == skill:
            return node.binding
    raise ValueError(f"task {task.name} does not call skill {skill!r}")


def summarise(outcomes: list[dict]) -> dict:
    """Per skill: the demonstrations' jerk range and, per encoder, the mean of each row over demonstrations."""
    skills: dict[str, dict] = {}
    for outcome in outcomes:
        if outcome["status"] != "ok":
            entry = skills.setdefault(outcome["spec"]["options"]["skill"], {"encoders": {}, "errors": {}})
            entry["errors"][outcome["spec"]["encoder"]] = outcome.get("error", "error")
            continue
        entry = skills.setdefault(outcome["skill"], {"encoders": {}, "errors": {}})
        entry["demos"] = len(outcome["demos"])
        entry["demo_jerk"] = [round(min(outcome["demo_jerk"]), 2), round(max(outcome["demo_jerk"]), 2)]
        entry["encoders"][outcome["encoder"]] = {
            key: float(np.mean([d[key] for d in outcome["demos"]])) for key, _ in ROWS}
    return {"campaign": "reproduction", "skills": skills}


def render(summary: dict) -> str:
    """One markdown table per skill, laid out like the study's: ours, then the study's three encoders."""
    from skilldsl.evaluation.report import table

    parts = ["## Reproduction of the demonstrations (cf. the study's Tables II-IV)",
             "Means over each skill's demonstrations, every one regenerated from its own start and goal with its "
             "own duration. RMSEs pair samples by phase and by time since the start (the study's eq. 11). J is the "
             "integrated squared jerk of the reproduction in m^2/s^5; the study prints m/s^3, so compare the ranking "
             "of encoders, not the values."]
    for skill, entry in summary["skills"].items():
        encoders = list(entry["encoders"])
        study = STUDY_TABLES.get(skill)
        header = ["", *encoders] + ([f"study {e}" for e in STUDY_ENCODERS] if study else [])
        rows = []
        for key, label in ROWS:
            ours = [_number(entry["encoders"][e][key]) for e in encoders]
            theirs = [_number(v) for v in study[STUDY_ROW[key]]] if study else []
            rows.append([label, *ours, *theirs])
        number = STUDY_TABLE_NUMBER.get(skill)
        title = f"### {skill.upper()}" + (f" (cf. Table {number})" if number else "")
        notes = f"{entry.get('demos', 0)} demonstrations"
        if "demo_jerk" in entry:
            notes += f"; their own J spans {entry['demo_jerk'][0]}-{entry['demo_jerk'][1]} m^2/s^5"
        if entry["errors"]:
            notes += "; errors: " + "; ".join(f"{e}: {why}" for e, why in entry["errors"].items())
        parts += [title, table(header, rows), notes + "."]
    return "\n\n".join(parts) + "\n"


def _number(value: float) -> str:
    return f"{value:.4f}" if abs(value) < 100 else f"{value:.1f}"


CAMPAIGN = Campaign(
    "reproduction", "every demonstration reproduced by each encoder: RMSE, Hausdorff, jerk (the study's Tables "
    "II-IV)", build, episode, summarise, render, None, calls_skills, in_all=False, scenes=False)
