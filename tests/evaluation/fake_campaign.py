"""A campaign of cheap, slow-enough episodes for the ``skilldsl eval`` resume tests, registered on import;
:func:`main` is ``skilldsl``'s, with this campaign available."""

from __future__ import annotations

import time

import fake_episodes

from skilldsl.cli import main  # noqa: F401 - the tests run `fake_campaign.main(argv)` in a subprocess
from skilldsl.evaluation.campaign import Campaign, EpisodeSpec, register_campaign, task_named

TASK = "task fake_campaign\ntree {\n    set bb.x = 1\n}\n"
EPISODE_SECONDS = 0.25


def build(target, settings) -> list[EpisodeSpec]:
    return [EpisodeSpec("fake", target.task, encoder="enc", seed=1000 * settings.seed + trial)
            for trial in range(settings.trials)]


def episode(spec: dict) -> dict:
    time.sleep(EPISODE_SECONDS)
    return fake_episodes.noisy(spec)


def summarise(outcomes: list[dict]) -> dict:
    return {"episodes": len(outcomes), "values": [o["value"] for o in outcomes],
            "seeds": [o["spec"]["seed"] for o in outcomes]}


def render(summary: dict) -> str:
    return f"{summary['episodes']} fake episodes"


CAMPAIGN = register_campaign(Campaign("fake", "cheap episodes for tests", build, episode, summarise, render,
                                      applies=task_named("fake_campaign"), exclusive=True))
