"""Evaluation campaigns: many scored episodes in parallel, tables like the study's, JSON and figures.

    from skilldsl.evaluation import Settings, Target, campaigns, run_campaign
    campaign = campaigns()["task"]
    specs = campaign.build(Target("tasks/pour_drink.task"), Settings(encoders=("gmr", "dmp"), scenes=10))
    outcomes = run_campaign(specs, campaign.episode, workers=2)
    print(campaign.render(campaign.summarise(outcomes)))

Modules: :mod:`~skilldsl.evaluation.campaign` (episode specs, the parallel runner, the campaign registry),
:mod:`~skilldsl.evaluation.judge` (ground-truth scoring, evaluation only), :mod:`~skilldsl.evaluation.episode`
(one scored run on the PyBullet cell), :mod:`~skilldsl.evaluation.generalisation` (Table V),
:mod:`~skilldsl.evaluation.tasks` (Table VI), :mod:`~skilldsl.evaluation.report`,
:mod:`~skilldsl.evaluation.plots`. Other campaigns register themselves with :func:`register_campaign`.
"""

__all__ = ["Campaign", "EpisodeSpec", "Settings", "Target", "campaigns", "register_campaign", "run_campaign",
           "load_builtin_campaigns"]

# The runner pulls multiprocessing and concurrent.futures: imported on first use, so that the command line
# (which reads skilldsl.evaluation.splits for its options) starts without them.
_FROM_CAMPAIGN = frozenset(__all__) - {"load_builtin_campaigns"}


def __getattr__(name: str):
    if name not in _FROM_CAMPAIGN:
        raise AttributeError(f"module 'skilldsl.evaluation' has no attribute {name!r}")
    from skilldsl.evaluation import campaign

    value = getattr(campaign, name)
    globals()[name] = value
    return value


#: modules that register campaigns on import (missing ones are skipped: issues 5 and 6 add theirs here)
CAMPAIGN_MODULES = ("skilldsl.evaluation.generalisation", "skilldsl.evaluation.tasks",
                    "skilldsl.evaluation.peg_ring", "skilldsl.evaluation.wiping",
                    "skilldsl.evaluation.reproduction")


def load_builtin_campaigns() -> None:
    """Import every module of :data:`CAMPAIGN_MODULES` that exists, so that its campaign is registered."""
    import importlib

    for name in CAMPAIGN_MODULES:
        try:
            importlib.import_module(name)
        except ModuleNotFoundError as error:
            if error.name != name:
                raise
