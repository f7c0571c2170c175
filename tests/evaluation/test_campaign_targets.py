"""Which campaigns `skilldsl eval` runs for which task: each experiment's own, never a meaningless one."""

from pathlib import Path

import pytest

from skilldsl.evaluation import load_builtin_campaigns
from skilldsl.evaluation.campaign import Target, campaigns

TASKS = Path(__file__).resolve().parents[2] / "tasks"


@pytest.mark.parametrize("task, expected", [
    ("pour_drink.task", {"generalisation", "task"}),
    ("peg_ring.task", {"peg_ring"}),
    ("wipe_table.task", {"wiping"}),
])
def test_campaigns_that_fit_each_experiment(task, expected):
    load_builtin_campaigns()
    target = Target(str(TASKS / task))
    fitting = {name for name, campaign in campaigns().items() if campaign.applies(target)}
    assert fitting == expected
