"""Evaluation campaigns: many scored episodes in parallel, tables like the study's, JSON and figures.

    from skilldsl.evaluation import Settings, Target, campaigns, run_campaign
    campaign = campaigns()["task"]
    specs = campaign.build(Target("tasks/pour_drink.task"), Settings(encoders=("gmr", "dmp"), scenes=10))
    outcomes = run_campaign(specs, campaign.episode, workers=2)
    print(campaign.render(campaign.summarise(outcomes)))

Modules: :mod:`~skilldsl.evaluation.campaign` (episode specs, the parallel runner, the campaign registry),
:mod:`~skilldsl.evaluation.judge` (ground-truth scoring, evaluation only: the ``pick_place_pour`` scorer),
:mod:`~skilldsl.evaluation.episode` (one scored run on the PyBullet cell, through :mod:`skilldsl.launch`),
:mod:`~skilldsl.evaluation.generalisation` (Table V),
:mod:`~skilldsl.evaluation.tasks` (Table VI), :mod:`~skilldsl.evaluation.report`,
:mod:`~skilldsl.evaluation.plots`. Plugins bring other campaigns (:mod:`skilldsl.plugins`: the peg-in-ring
and wiping experiments' are theirs); from Python, :func:`register_campaign` adds one. The campaigns above are
a plugin too, declared in skilldsl's pyproject.toml: :func:`register`.
"""

from skilldsl.lazy import lazy_attributes

__all__ = ["Campaign", "EpisodeSpec", "Settings", "Target", "campaigns", "register_campaign", "run_campaign",
           "load_builtin_campaigns", "register"]

# The runner pulls multiprocessing and concurrent.futures: imported on first use, so that the command line
# (which reads skilldsl.evaluation.splits for its options) starts without them.
_FROM_CAMPAIGN = frozenset(__all__) - {"load_builtin_campaigns", "register"}


__getattr__ = lazy_attributes(__name__, dict.fromkeys(_FROM_CAMPAIGN, "skilldsl.evaluation.campaign"))


def register(registry) -> None:
    """The plugin of skilldsl's generic campaigns (generalisation: Table V, task: Table VI, reproduction) and
    of the POUR_DRINK cell's scorer, ``pick_place_pour`` (:class:`~skilldsl.evaluation.judge.PickPlacePour`)."""
    from skilldsl.hyperparameters import Param

    registry.scorer("pick_place_pour", "skilldsl.evaluation.judge:PickPlacePour",
                    options=(Param("container", ("str",), default="container"),
                             Param("box", ("str",), default="drop_box")),
                    doc="PICK, PLACE and POUR scored from ground truth (the study's task success)")
    registry.campaign("skilldsl.evaluation.generalisation:CAMPAIGN")
    registry.campaign("skilldsl.evaluation.tasks:CAMPAIGN")
    registry.campaign("skilldsl.evaluation.reproduction:CAMPAIGN")


def load_builtin_campaigns() -> None:
    """Load every plugin, and so its campaigns, now (:func:`campaigns` loads them on first use anyway)."""
    from skilldsl.plugins import load_all

    load_all()
