"""Table wiping with force control and recovery from disturbances (issue 6; the skill-transfer paper's
first experiment).

Importing this package registers its task-language actions and conditions (:mod:`skilldsl.wiping.actions`).
"""

from skilldsl.wiping.actions import register
from skilldsl.wiping.disturbance import Disturbance, DisturbanceInjector, parse_disturbance
from skilldsl.wiping.plan import WipePlan

register()


def _run_in_wiping_cell(task_path, params=None, seed=0, trace=None, max_time=240.0, disturbances=(), recorder=None,
                        listener=None, arm=None):
    from skilldsl.wiping.episode import run_wipe_task

    pushes = [parse_disturbance(text) if isinstance(text, str) else text for text in disturbances]
    return run_wipe_task(task_path, params, seed=seed, disturbances=pushes, trace=trace, max_time=max_time,
                         recorder=recorder, listener=listener, arm=arm)


def _register_cell() -> None:
    from skilldsl.api import register_cell

    register_cell(__name__, _run_in_wiping_cell)


_register_cell()

__all__ = ["Disturbance", "DisturbanceInjector", "WipePlan", "parse_disturbance", "register"]
