"""The components a scene names that a plugin registers (its ``scorer``), and the check of their options.

A scene says ``scorer: parts_in_zone`` or ``scorer: {kind: parts_in_zone, parts: part, ...}``; the plugin
that registers ``parts_in_zone`` (:meth:`skilldsl.plugins.Registry.scorer`) declares which options it takes,
each a :class:`~skilldsl.hyperparameters.Param`. :func:`bind_options` checks a scene's options against that
declaration (the scene file loader, with located errors, and the run, with defaults filled in).
"""

from __future__ import annotations

from typing import Any

from skilldsl.errors import UserError
from skilldsl.hyperparameters import check


class OptionError(UserError):
    """An option of a component that its declaration refuses; ``field`` names it, ``unknown`` says whether the
    name itself is wrong (not its value)."""

    def __init__(self, field: str, message: str, unknown: bool = False):
        super().__init__(f"{field}: {message}")
        self.field, self.reason, self.unknown = field, message, unknown


def scorer_declaration(kind: str):
    """The :class:`~skilldsl.plugins.ScorerDeclaration` of scorer ``kind`` (loads the installed plugins);
    a :class:`UserError` when no plugin registers it."""
    from skilldsl.plugins import scorer, scorers

    declaration = scorer(kind)
    if declaration is None:
        raise UserError(f"unknown scorer {kind!r} (registered by the installed plugins: "
                        f"{', '.join(sorted(scorers())) or 'none'})")
    return declaration


def bind_options(declaration, options: dict[str, Any]) -> dict[str, Any]:
    """``options`` checked against ``declaration.options`` and completed with their defaults; raises
    :class:`OptionError` for an unknown, missing or invalid option."""
    declared = {param.name: param for param in declaration.options}
    for name in options:
        if name not in declared:
            known = ", ".join(declared) or "none"
            raise OptionError(name, f"not an option of scorer {declaration.name!r} (its options: {known})", True)
    bound = {}
    for name, param in declared.items():
        if name not in options:
            if param.default is None:
                raise OptionError(name, f"missing: scorer {declaration.name!r} needs it ({param.describe()})")
            bound[name] = param.default
            continue
        try:
            check("", param, options[name])
        except UserError as error:
            raise OptionError(name, error.message.removeprefix(f"{name} ")) from None
        bound[name] = options[name]
    return bound
