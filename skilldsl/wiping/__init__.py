"""Table wiping with force control and recovery from disturbances (the skill-transfer paper's first
experiment).

A plugin (:mod:`skilldsl.plugins`): a task that imports it (``import skilldsl.wiping``) can use the actions
``wipe_plan`` and ``wipe_row`` and the conditions ``off_track()`` and ``table_clear()``
(:mod:`skilldsl.wiping.actions`), and ``skilldsl run`` runs it in the wiping cell; the ``wiping`` campaign of
``skilldsl eval`` is its (:mod:`skilldsl.wiping.campaign`).
"""

__all__ = ["register"]


def register(registry) -> None:
    """The wiping plugin: its task-language leaves, its cell and its campaign (all imported on first use)."""
    registry.action("wipe_plan", {"start": "vector", "end": "vector", "rows": "number", "spacing": "number"},
                    factory="skilldsl.wiping.actions:make_wipe_plan", required=("start", "end"), long_running=False,
                    doc="start a pass over the wiping rows")
    registry.action("wipe_row", {"force": "number", "tolerance": "number", "skill": "string"},
                    factory="skilldsl.wiping.actions:make_wipe_row", required=(), long_running=True,
                    doc="skill 3: wipe the current row holding a contact force")
    registry.condition("off_track", (), function="skilldsl.wiping.actions:off_track",
                       doc="the tool left the wiping track")
    registry.condition("table_clear", (), function="skilldsl.wiping.actions:table_clear",
                       doc="no part outside the target zone")
    registry.cell(_run_in_wiping_cell)
    registry.campaign("skilldsl.wiping.campaign:CAMPAIGN")


def _run_in_wiping_cell(task_path, params=None, seed=0, trace=None, max_time=240.0, disturbances=(), recorder=None,
                        listener=None, arm=None):
    from skilldsl.wiping.disturbance import parse_disturbance
    from skilldsl.wiping.episode import run_wipe_task

    pushes = [parse_disturbance(text) if isinstance(text, str) else text for text in disturbances]
    return run_wipe_task(task_path, params, seed=seed, disturbances=pushes, trace=trace, max_time=max_time,
                         recorder=recorder, listener=listener, arm=arm)

