"""How far a POUR_DRINK episode got, as a number and a label (Table VI's cells and its scenario figure)."""

from __future__ import annotations

from skilldsl.evaluation.judge import SKILL_KINDS


def progress(outcome: dict) -> int:
    """How far an episode got (:data:`PROGRESS` labels): 0 error, 1-3 the first failed skill (PICK, PLACE,
    POUR), 4 every skill succeeded but the arm collided, 5 success."""
    if outcome["status"] != "ok":
        return 0
    if outcome["success"]:
        return 5
    return next((i + 1 for i, kind in enumerate(SKILL_KINDS) if not outcome["ssr"][kind]), 4)


#: labels of :func:`progress`
PROGRESS = ("error", "PICK failed", "PLACE failed", "POUR failed", "collision", "success")
