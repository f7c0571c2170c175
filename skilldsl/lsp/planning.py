"""The plan's warnings in the editor (``skilldsl check --plan`` on the document), only when asked.

Planning runs the task's tree as a dry run and checks every motion (:mod:`skilldsl.planning`): seconds of work,
so the server plans on the ``skilldsl.plan`` command, or on save when the client's initialization options say
``{"planOnSave": true}`` (with ``planScene`` and ``planArm`` as ``check --plan``'s ``--scene`` and ``--arm``).
The warnings stay until the text changes. A document with errors is not planned, nor one that imports a module
from outside skilldsl (compiling it would run that module's code; ``skilldsl check --plan`` plans it).
"""

from __future__ import annotations

from dataclasses import dataclass

from skilldsl.errors import UserError
from skilldsl.lang.errors import Diagnostic
from skilldsl.lsp.analysis import Analysis

PLAN_COMMAND = "skilldsl.plan"


@dataclass(frozen=True)
class PlanSettings:
    """When and where the server plans (from the client's initialization options)."""

    on_save: bool = False
    scene: str | None = None
    arm: str | None = None

    @classmethod
    def from_options(cls, options) -> PlanSettings:
        options = options if isinstance(options, dict) else {}
        scene, arm = options.get("planScene"), options.get("planArm")
        return cls(bool(options.get("planOnSave", False)), scene if isinstance(scene, str) else None,
                   arm if isinstance(arm, str) else None)


def plan_document(analysis: Analysis, settings: PlanSettings) -> tuple[list[Diagnostic], str]:
    """The plan's warnings for the analysed document, and a one-line summary (why not, when it is not planned)."""
    if analysis.task is None or any(d.severity == "error" for d in analysis.diagnostics):
        return [], "not planned: the task has errors"
    foreign = [i.module for i in analysis.task.imports if not i.module.startswith("skilldsl")]
    if foreign:
        return [], (f"not planned: the task imports {', '.join(foreign)} (its code would run); "
                    "skilldsl check --plan plans it")
    from skilldsl.planning import plan_task

    try:
        report = plan_task(analysis.task, scene=settings.scene, arm=settings.arm)
    except UserError as error:
        return [], f"not planned: {error}"
    return report.warnings + report.skipped, report.summary()
