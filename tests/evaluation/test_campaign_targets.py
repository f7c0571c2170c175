"""Which campaigns `skilldsl eval TASK` runs: an experiment's own campaign, not the generic ones besides it."""

from pathlib import Path

import pytest

from skilldsl.evaluation import load_builtin_campaigns
from skilldsl.evaluation.campaign import Target, campaigns_for

TASKS = Path(__file__).resolve().parents[2] / "tasks"


@pytest.mark.parametrize("task, expected", [
    ("pour_drink.task", {"generalisation", "task"}),
    ("peg_ring.task", {"peg_ring"}),
    ("wipe_table.task", {"wiping"}),
])
def test_campaigns_that_fit_each_experiment(task, expected):
    load_builtin_campaigns()
    target = Target(str(TASKS / task))
    assert {campaign.name for campaign in campaigns_for(target)} == expected
