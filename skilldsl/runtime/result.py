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
    leaves, the final status of every node, and where the trace was written."""

    status: str
    duration: float
    ticks: int
    reason: str = ""
    outcomes: list[NodeOutcome] = field(default_factory=list)
    node_status: dict[str, str] = field(default_factory=dict)
    trace_path: str | None = None
    wall_time: float = 0.0

    @property
    def succeeded(self) -> bool:
        return self.status == "SUCCESS"

    def skills(self) -> list[NodeOutcome]:
        """Outcomes of the skill actions only, in the order they ended."""
        return [o for o in self.outcomes if o.kind == "skill"]

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)
