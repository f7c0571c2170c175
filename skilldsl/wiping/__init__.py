"""Table wiping with force control and recovery from disturbances (the skill-transfer paper's first
experiment).

A plugin (:mod:`skilldsl.plugins`): a task that imports it (``import skilldsl.wiping``) can use the actions
``wipe_plan`` and ``wipe_row`` and the conditions ``off_track()`` and ``table_clear()``
(:mod:`skilldsl.wiping.actions`); scenes can name its scorer ``parts_in_zone``
(:mod:`skilldsl.wiping.scoring`), as the wiping cell's scene does (``tasks/scenes/wipe_table.yaml``, written by
:mod:`skilldsl.wiping.scene`); the ``wiping`` campaign of ``skilldsl eval`` is its
(:mod:`skilldsl.wiping.campaign`).
"""

__all__ = ["register"]


def register(registry) -> None:
    """The wiping plugin: its task-language leaves, its scorer and its campaign (all imported on first use)."""
    from skilldsl.hyperparameters import Param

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
    registry.scorer("parts_in_zone", "skilldsl.wiping.scoring:PartsInZone",
                    options=(Param("parts", ("str",)), Param("end", ("list",)), Param("direction", ("list",)),
                             Param("margin", ("float",), default=0.0)),
                    doc="the parts of a scatter group swept beyond the end line (ground truth)")
    registry.campaign("skilldsl.wiping.campaign:CAMPAIGN")
