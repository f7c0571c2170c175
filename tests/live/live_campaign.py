"""A campaign of cheap episodes that fail on odd seeds and record themselves on the kinematic robot (for
``skilldsl eval --live``), registered on import; :func:`main` is ``skilldsl``'s, with this campaign available."""

from __future__ import annotations

import time

import skilldsl
from skilldsl.cli import main  # noqa: F401 - the test runs `live_campaign.main(argv)` in a subprocess
from skilldsl.evaluation.campaign import Campaign, EpisodeSpec, register_campaign, task_named
from skilldsl.replay import RunRecorder
from skilldsl.robot.kinematic import KinematicRobot

TASK = 'task live_campaign\ntree {\n    sequence memory "main" {\n        set bb.x = 1\n        wait(0.2 s)\n    }\n}\n'
EPISODE_SECONDS = 0.4


def build(target, settings) -> list[EpisodeSpec]:
    return [EpisodeSpec("livefake", target.task, encoder="enc", seed=trial) for trial in range(settings.trials)]


def episode(spec: dict) -> dict:
    time.sleep(EPISODE_SECONDS)
    folder = spec["options"].get("record")
    if folder is not None:
        recorder = RunRecorder(folder)
        skilldsl.run_task(spec["task"], robot=KinematicRobot(), trace=recorder.trace_path, recorder=recorder.attach)
        recorder.close()
    success = spec["seed"] % 2 == 0
    return {"success": success, "reason": "" if success else f"dropped it (seed {spec['seed']})"}


def summarise(outcomes: list[dict]) -> dict:
    return {"episodes": len(outcomes), "succeeded": sum(o["success"] for o in outcomes)}


def render(summary: dict) -> str:
    return f"## Rates\n\n| episodes | succeeded |\n|---|---|\n| {summary['episodes']} | {summary['succeeded']} |\n"


CAMPAIGN = register_campaign(Campaign("livefake", "cheap recorded episodes", build, episode, summarise, render,
                                      applies=task_named("live_campaign"), exclusive=True, scenes=False))
