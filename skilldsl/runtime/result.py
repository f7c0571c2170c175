"""What a run gives back: :class:`RunResult`, with one :class:`NodeOutcome` per finished action."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any


@dataclass
class NodeOutcome:
    """How one run of an action or skill leaf ended: ``status`` is SUCCESS, FAILURE or HALTED; times are
    robot-clock seconds from the start of the run."""

    node: str
    kind: str
    status: str
    start: float
    end: float
    message: str = ""
    source: str | None = None


@dataclass
class RunResult:
    """The result of :func:`run`: ``status`` SUCCESS or FAILURE (a time limit or an interruption is a
    FAILURE, with ``reason``), ``duration`` [s of robot time], ``ticks``, per-run ``outcomes`` of the action
    leaves, the final status of every node, where the trace was written, and the ``score`` of the scene's
    scorer (a :class:`skilldsl.launch.scoring.Score`; None when the scene has none)."""

    status: str
    duration: float
    ticks: int
    reason: str = ""
    outcomes: list[NodeOutcome] = field(default_factory=list)
    node_status: dict[str, str] = field(default_factory=dict)
    trace_path: str | None = None
    wall_time: float = 0.0
    score: Any = None

    @property
    def succeeded(self) -> bool:
        """The tree ended in SUCCESS."""
        return self.status == "SUCCESS"

    @property
    def passed(self) -> bool:
        """The tree ended in SUCCESS and, where the run was scored, the scorer agrees."""
        return self.succeeded and (self.score is None or bool(self.score.success))

    def skills(self) -> list[NodeOutcome]:
        """Outcomes of the skill actions only, in the order they ended."""
        return [o for o in self.outcomes if o.kind == "skill"]

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)
