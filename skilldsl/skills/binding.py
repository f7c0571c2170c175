"""A skill as a task binds it: the skill folder, the encoder, the task's hyperparameters and per-call defaults.

The compiler makes one binding per declared skill (:mod:`skilldsl.compiler.leaves`); the skill action
(:mod:`skilldsl.nodes.skill_action`) asks it for the fitted encoder, trained on first use.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from skilldsl.encoders import Encoder


@dataclass
class SkillBinding:
    """A skill declared by a task: its folder, encoder, hyperparameter overrides and default per-call
    parameters. The encoder is trained on first use and cached in the skill folder (:mod:`skilldsl.skills.folder`)."""

    name: str
    folder: Path
    encoder_name: str | None = None
    hyperparameters: dict[str, Any] = field(default_factory=dict)
    #: per-call parameter defaults, as run-time values: ``fn(environment) -> value``
    defaults: dict[str, Callable[[Any], Any]] = field(default_factory=dict)
    _skill: Any = field(default=None, repr=False)
    _encoder: Encoder | None = field(default=None, repr=False)

    @property
    def skill(self):
        if self._skill is None:
            from skilldsl.skills.folder import Skill  # heavy imports (encoders) only when a skill is used

            self._skill = Skill.load(self.folder)
        return self._skill

    def needs_training(self) -> bool:
        """Whether the first use will train the model (none cached, one older than the demonstrations, or a
        damaged one); an up-to-date model is loaded now."""
        return self.model_problem() is not None

    def model_problem(self):
        """Why the first use would train the model, as the error that refusing to train raises: a
        :class:`~skilldsl.errors.SkillError` (missing, out of date) or :class:`~skilldsl.errors.ModelError`
        (damaged); None when the model is up to date (it is loaded now)."""
        if self._encoder is not None:
            return None
        from skilldsl.errors import ModelError, SkillError

        try:
            self._encoder = self.skill.encoder(self.encoder_name, self.hyperparameters or None,
                                               train_if_missing=False)
        except (SkillError, ModelError) as problem:
            return problem
        return None

    def encoder(self) -> Encoder:
        """The fitted encoder (trains and saves it when the cached model is missing or stale)."""
        if self._encoder is None:
            self._encoder = self.skill.encoder(self.encoder_name, self.hyperparameters or None)
        return self._encoder
