"""Scoring a run: what a scorer is given, what it does and what it gives back.

A scene names its scorer (``scorer: parts_in_zone``); a plugin registers it
(:meth:`skilldsl.plugins.Registry.scorer`) with a factory called once per run, before the first tick, as
``factory(robot, run, **options)``: ``robot`` the robot the run is on, ``run`` the :class:`RunInfo`, the
options the scene's (checked against the declaration, defaults filled in). The scorer it returns

- may watch the robot during the run (``robot.add_step_callback``), reading ground truth only through
  :mod:`skilldsl.sim.scoring`, never through the control code;
- hears every action's outcome as it ends (``hear(outcome, node)``, optional; ``node`` is the py_trees
  behaviour, None for a node the tree does not hold);
- gives the verdict once the tree has ended: ``score(result) -> Score``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any


@dataclass
class Score:
    """A scorer's verdict on a run: ``success``, a one-line ``summary`` ("12 of 12 parts in the zone"),
    ``details`` (JSON-able: what a campaign reports) and the scorer's name (the run fills it in)."""

    success: bool
    summary: str = ""
    details: dict[str, Any] = field(default_factory=dict)
    scorer: str = ""


@dataclass
class RunInfo:
    """What a scorer may know of the run it scores: the compiled task (``task.params``, ``task.task.marker_ids``,
    ``task.root``), the scene, the run's context (``context.services``: what the leaves shared), the
    disturbances applied (filled in before the first tick, each with what actually happened) and the seed."""

    task: Any
    scene: Any
    context: Any
    seed: int = 0
    disturbances: list = field(default_factory=list)


def make_scorer(component, robot, run: RunInfo):
    """The scorer of ``component`` (a :class:`~skilldsl.scenes.fixtures.ComponentSpec`) for this run."""
    from skilldsl.scenes.components import bind_options, scorer_declaration

    declaration = scorer_declaration(component.kind)
    return declaration.factory(robot, run, **bind_options(declaration, component.options))
