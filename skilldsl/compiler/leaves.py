"""Compiling the leaves of a task tree (the :class:`~skilldsl.compiler.tree.Compiler` mixes this in).

Each ``_<nodetype>`` method turns one AST leaf into a skilldsl behaviour (:mod:`skilldsl.nodes`); the
compiler provides ``value`` (run-time Values), ``static`` (compile-time values), ``reporter``, ``task``,
``base`` (the task's folder), ``scopes``, ``bindings`` and ``actions``.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import py_trees

from skilldsl import nodes
from skilldsl.encoders.params import encoder_spec
from skilldsl.errors import UserError
from skilldsl.lang import ast
from skilldsl.lang.constants import NOT_LITERAL as _NOT_LITERAL
from skilldsl.lang.constants import literal as _literal
from skilldsl.lang.format import format_expr
from skilldsl.nodes.context import Value

_BUILTIN_CONDITIONS = {"marker_visible", "holding", "force_above", "near"}


class LeafCompiler:
    """Leaf compilation methods (a mixin of :class:`skilldsl.compiler.tree.Compiler`)."""

    # --- leaves -------------------------------------------------------------------------------------------
    def _condition(self, node: ast.Condition):
        expr, source, name = node.expr, _where(node), describe(node.expr, self.shown_arguments())
        if isinstance(expr, ast.Call) and expr.function in _BUILTIN_CONDITIONS:
            args = [self.value(arg) for arg in expr.args]
            if expr.function == "marker_visible" and len(args) == 1:
                return nodes.MarkerVisible(name, args[0], source=source)
            if expr.function == "holding" and not args:
                return nodes.Holding(name, source=source)
            if expr.function == "force_above" and len(args) == 1:
                return nodes.ForceAbove(name, args[0], source=source)
            if expr.function == "near" and len(args) == 4:
                return nodes.Near(name, b=args[1], a=args[0], position_tol=args[2], angle_tol_deg=_degrees(args[3]),
                                  source=source)
        if (isinstance(expr, ast.Binary) and isinstance(expr.left, ast.Blackboard)
                and expr.op in nodes.COMPARISONS and _literal(expr.right) is not _NOT_LITERAL
                and self.entries.parent is None):  # the task's own blackboard (it names entries in messages)
            return nodes.BlackboardCompare(name, expr.left.name, expr.op, self.value(expr.right), source=source)
        return nodes.ExpressionCondition(name, self.value(expr), source=source)

    def _skillcall(self, node: ast.SkillCall):
        declaration = self.task.skill(node.skill)
        if declaration is None:
            self.reporter.unknown("skill", node.skill, node.span, [s.name for s in self.task.skills])
            return py_trees.behaviours.Failure(node.skill)
        binding = self.binding(declaration)
        if node.goal is None:
            self.reporter.error(f"skill '{node.skill}' needs a goal", node.span)
        params = {option.name: self.value(option.value) for option in node.params}
        if binding is not None:
            self.check_skill_params(binding, node.params)
        return nodes.SkillAction(node.skill, binding, goal=self.value(node.goal), start=self.value(node.start),
                                 params=params, source=_where(node))

    def binding(self, declaration: ast.Skill) -> nodes.SkillBinding | None:
        """The (cached) skill binding of a declaration: its skill.yaml is read now, training waits."""
        if declaration.name in self.bindings:
            return self.bindings[declaration.name]
        from skilldsl.encoders import encoder_class
        from skilldsl.skills.folder import Skill

        folder = Path(os.path.normpath(self.base / declaration.path))
        outer, self.scopes = self.scopes, ()
        try:
            skill = Skill.load(folder)
            encoder = declaration.encoder or skill.default_encoder
            encoder_class(encoder)
            hyperparameters = {o.name: self.static(o.value, f"hyperparameter '{o.name}'")
                               for o in declaration.hyperparameters}
            defaults = {o.name: self.value(o.value) for o in declaration.params}
        except UserError as error:
            self.reporter.error(f"skill '{declaration.name}': {error}", declaration.span)
            return None
        finally:
            self.scopes = outer
        binding = nodes.SkillBinding(declaration.name, folder, encoder, hyperparameters, defaults, _skill=skill)
        self.bindings[declaration.name] = binding
        self.check_skill_params(binding, declaration.params)
        return binding

    def check_skill_params(self, binding: nodes.SkillBinding, options: tuple[ast.Option, ...]) -> None:
        accepted = encoder_spec(binding.encoder_name).skill_call_params()
        for option in options:
            if option.name not in accepted:
                self.reporter.unknown(f"parameter of skill '{binding.name}' (encoder {binding.encoder_name})",
                                      option.name, option.span, accepted)

    def _gripper(self, node: ast.Gripper):
        opening = {"open": 1.0, "close": 0.0}.get(node.command)
        if opening is None:
            self.reporter.unknown("gripper command", node.command, node.span, ["open", "close"])
            opening = 1.0
        return nodes.Gripper(f"gripper {node.command}", opening, source=_where(node))

    def _movehome(self, node: ast.MoveHome):
        return nodes.MoveHome("home", self.value(node.duration), source=_where(node))

    def _wait(self, node: ast.Wait):
        seconds = self.value(node.seconds)
        literal = _literal(node.seconds)
        label = f"wait {literal:g} s" if isinstance(literal, (int, float)) else "wait"
        return nodes.Wait(label, seconds, source=_where(node))

    def _look(self, node: ast.Look):
        markers = [self.value(m) if not isinstance(m, ast.Name) or self.task.marker(m.name) is None else m.name
                   for m in node.markers] or [m.name for m in self.task.markers]
        return nodes.Look("look", markers, source=_where(node))

    def _setblackboard(self, node: ast.SetBlackboard):
        more = [(self.entry_key(o.name, o.span), self.value(o.value)) for o in node.more]
        label = "set " + ", ".join([node.key, *(o.name for o in node.more)])
        key = self.entry_key(node.key, node.span)
        return nodes.SetBlackboard(label, key, self.value(node.value), source=_where(node), more=more,
                                   types=self.types_of([key, *dict(more)]))

    def _actioncall(self, node: ast.ActionCall):
        spec = self.actions.get(node.action)
        if spec is None:
            self.reporter.unknown("action", node.action, node.span, self.actions)
            return py_trees.behaviours.Failure(node.action)
        factory = getattr(spec, "factory", spec)
        outputs, inputs = getattr(spec, "outputs", {}), getattr(spec, "inputs", {})
        arguments = {o.name: self.output_port(o, outputs[o.name]) if o.name in outputs
                     else nodes.InputPort(o.name, self.value(o.value)) if o.name in inputs
                     else self.static(o.value, f"argument '{o.name}' of action '{node.action}'") for o in node.args}
        try:
            behaviour = factory(**arguments)
        except Exception as error:  # user code: report it at the call site
            self.reporter.error(f"action '{node.action}' could not be built: {type(error).__name__}: {error}",
                                node.span)
            return py_trees.behaviours.Failure(node.action)
        if not isinstance(behaviour, py_trees.behaviour.Behaviour):
            self.reporter.error(f"the factory of action '{node.action}' returned {type(behaviour).__name__}, "
                                "not a py_trees Behaviour", node.span)
            return py_trees.behaviours.Failure(node.action)
        if isinstance(behaviour, nodes.Leaf) and behaviour.source is None:
            behaviour.source = _where(node)
        if isinstance(behaviour, nodes.UserAction):  # shown under the name the task uses, not the function's
            behaviour.name = node.action
        return behaviour


def _where(node: ast.Node) -> str | None:
    return str(node.span) if node.span is not None else None


def _degrees(value: Value) -> Value:
    """Angles are radians inside; :class:`~skilldsl.nodes.Near` takes its angular tolerance in degrees."""
    return lambda env: float(np.degrees(value(env)))


def describe(expr: ast.Expr, shown: dict[str, str] | None = None) -> str:
    """A short label of a condition for displays and traces: ``marker_visible(box)``, ``bb.done``.
    ``shown`` gives the text of names known when compiling (a subtree's arguments)."""
    return format_expr(expr, short=True, names=shown)


def hook_label(hook: ast.Hook, shown: dict[str, str] | None = None) -> str:
    """The label of a pre-condition or post-action: ``skip_if bb.done``, ``on_success bb.n``."""
    if hook.condition is not None:
        return f"{hook.kind} {describe(hook.condition, shown)}"
    return f"{hook.kind} " + ", ".join(f"bb.{o.name}" for o in hook.assignments)
