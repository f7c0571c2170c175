"""The ``wiping`` campaign of ``skilldsl eval``: table wiping experiments 1-3 and random disturbed episodes
(the :mod:`skilldsl.wiping` plugin registers it).

Fits a task named ``wipe_table...`` (tasks/wipe_table.task, .yaml). ``--scenes N`` is the number of random
episodes (besides experiments 1-3), ``--seed`` the base seed, ``--split`` which random episodes (dev: those
development used, drawn from the base seed; test: from :func:`~skilldsl.evaluation.splits.set_seed`),
``--max-time`` each episode's time limit. Everything else is :mod:`skilldsl.wiping.experiments`.
"""

from __future__ import annotations

from skilldsl.evaluation.campaign import Campaign, Settings, Target, task_named
from skilldsl.evaluation.rates import Rate
from skilldsl.wiping.experiments import FORCE_RMS_GOAL, build_specs, episode, plot, render, summarise


def build(target: Target, settings: Settings) -> list:
    """Experiments 1-3, then ``settings.scenes`` random episodes of ``settings.split``, for ``target.task``
    (``--max-time``: the robot-time limit of each). The experiments are the paper's fixed set-ups, the same
    in both splits (as the study's scenarios are for the task campaign)."""
    return build_specs(target.task, settings.scenes, settings.seed, max_time=settings.max_time,
                       split=settings.split)


def rates(summary: dict) -> list[Rate]:
    """The random episodes' success, and those whose contact-force RMS error stayed within 20% of the set force."""
    rows = summary["campaign"]["episodes_detail"]
    within = FORCE_RMS_GOAL * summary["force_setpoint"]
    return [Rate("random/success", sum(bool(r["success"]) for r in rows), len(rows)),
            Rate("random/force_rms_within_20%", sum(bool(r["force_rms_error"] <= within) for r in rows), len(rows))]


CAMPAIGN = Campaign(
    "wiping", "table wiping (skill-transfer paper, experiments 1-3 and random pushes): task success, parts "
    "swept into the zone, contact-force RMS/max error, recoveries, Figure 7", build, episode, summarise,
    render, plot, task_named("wipe_table"), exclusive=True, rates=rates)
