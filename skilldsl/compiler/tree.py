"""Task AST -> a py_trees tree.

Composites and decorators are py_trees' own (Sequence/Selector with memory or reactive, Parallel, Retry,
Repeat, Inverter, FailureIsSuccess, SuccessIsFailure), plus the two py_trees lacks in the form a robot
needs (:class:`~skilldsl.nodes.ThresholdParallel`, :class:`~skilldsl.nodes.RobotClockTimeout`); leaves are
skilldsl's (:mod:`skilldsl.nodes`). A guard is a reactive ``Sequence(condition, child)``: the condition is
re-checked every tick and the child halted as soon as it is false. Subtree instances are expanded in place
with their arguments in scope.

Expressions stay expressions: each leaf argument becomes a :data:`~skilldsl.nodes.Value` that calls
:func:`skilldsl.lang.evaluate` when the leaf starts (literals are folded here). Counts, durations and
thresholds of composites and decorators are evaluated once, here, from the task's parameters.

    compiled = compile_task(load_task("tasks/pour_drink.task"), params={"drink": 3})
    result = skilldsl.runtime.run(compiled.tree, compiled.context(robot))
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import py_trees

from skilldsl import nodes
from skilldsl.compiler import decorators  # noqa: F401 - registers the decorators' compile functions
from skilldsl.compiler.blackboard import EntryCompiler
from skilldsl.compiler.leaves import LeafCompiler, describe, hook_label
from skilldsl.compiler.policy import compile_learn, compile_predict
from skilldsl.errors import UserError
from skilldsl.lang import ast, registry
from skilldsl.lang.constants import NOT_LITERAL, literal
from skilldsl.lang.errors import Reporter
from skilldsl.lang.kinds import compiler_of, kind_of_node, set_compiler
from skilldsl.nodes.context import Environment, MarkerNotVisible, RunContext, Value


@dataclass
class CompiledTask:
    """A compiled task: the py_trees tree plus what a run needs to make its :class:`RunContext`."""

    task: ast.Task
    root: py_trees.behaviour.Behaviour
    params: dict[str, Any]
    predicates: dict[str, Callable[..., bool]] = field(default_factory=dict)
    #: skill name -> binding, for every skill the tree uses
    skills: dict[str, nodes.SkillBinding] = field(default_factory=dict)
    #: blackboard key -> the value its declared entry starts with
    entries: dict[str, Any] = field(default_factory=dict)

    @property
    def tree(self) -> py_trees.trees.BehaviourTree:
        return py_trees.trees.BehaviourTree(self.root)

    def context(self, robot) -> RunContext:
        return RunContext(robot, params=dict(self.params), marker_ids=self.task.marker_ids,
                          predicates=dict(self.predicates), entries=dict(self.entries))


def evaluate(expr: ast.Expr, env) -> Any:
    """:func:`skilldsl.lang.evaluate.evaluate`, imported on first use."""
    from skilldsl.lang.evaluate import evaluate as lang_evaluate

    return lang_evaluate(expr, env)


def compile_task(task: ast.Task, params: Mapping[str, Any] | None = None,
                 actions: Mapping[str, Callable] | None = None,
                 predicates: Mapping[str, Callable] | None = None) -> CompiledTask:
    """Compile ``task`` (validated) with parameter values ``params`` (already typed; defaults fill the rest).

    ``actions`` and ``predicates`` are the user-registered functions (default: skilldsl.lang's registry).
    Raises :class:`~skilldsl.lang.errors.TaskError` for what only shows now (e.g. a skill folder's settings).
    """
    compiler = Compiler(task, params or {}, actions, predicates)
    root = compiler.compile()
    return CompiledTask(task, root, compiler.params, compiler.predicates, dict(compiler.bindings),
                        compiler.initial)


class _StaticEnvironment:
    """What compile-time evaluation sees: the task's parameters, and inside a subtree instance its own
    parameters (those whose arguments are known before the run)."""

    def __init__(self, params: Mapping[str, Any], scope: Mapping[str, Any] | None = None):
        self.params = params
        self.scope = scope or {}

    def param(self, name: str) -> Any:
        if name in self.scope:
            value = self.scope[name]
            if value is _RUN_TIME:
                raise _NotStatic(f"subtree parameter '{name}' is only known at run time")
            return value
        if name not in self.params:
            raise KeyError(f"unknown parameter '{name}'")
        value = self.params[name]
        if isinstance(value, nodes.LazyValue):
            raise _NotStatic(f"parameter '{name}' depends on perception")
        return value

    def root(self):
        return self

    def scoped(self, scope):
        return self

    def __getattr__(self, name: str):
        raise _NotStatic(f"{name}() is only known at run time")


_RUN_TIME = object()


class _NotStatic(Exception):
    """An expression that needs the robot, perception or the blackboard where a constant is required."""


class Compiler(LeafCompiler, EntryCompiler):
    """One compilation: walks the AST, collects diagnostics, builds behaviours."""

    def __init__(self, task: ast.Task, params: Mapping[str, Any], actions, predicates):
        self.task = task
        self.reporter = Reporter()
        self.base = Path(task.path).parent if task.path else Path(".")
        self.actions, self.predicates = _registry(task, actions, predicates)
        self.scopes: tuple[dict[str, Value], ...] = ()
        self.static_scope: dict[str, Any] = {}  # the current subtree's parameters known before the run
        self.bindings: dict[str, nodes.SkillBinding] = {}
        self.start_entries()
        self.params = self._bind_params(params)

    def compile(self) -> py_trees.behaviour.Behaviour:
        if self.task.tree is None:
            self.reporter.error("the task has no tree", self.task.span)
            self.reporter.raise_if_errors()
        self.initial = self.initial_entries()
        root = self.node(self.task.tree)
        self.reporter.raise_if_errors()
        return root

    # --- values -------------------------------------------------------------------------------------------
    def _bind_params(self, overrides: Mapping[str, Any]) -> dict[str, Any]:
        """Parameter values: ``overrides``, else the defaults; a default that needs perception (a pose of a
        marker) stays an expression, evaluated at run time wherever it is used."""
        values: dict[str, Any] = {}
        for param in self.task.params:
            if param.name in overrides:
                values[param.name] = overrides[param.name]
            elif param.default is not None:
                try:
                    values[param.name] = self._evaluate_static(param.default, values)
                except (_NotStatic, MarkerNotVisible):
                    values[param.name] = nodes.LazyValue(self.value(param.default))
                except UserError as error:
                    self.reporter.error(f"default of parameter '{param.name}': {error.message}", param.span)
            else:
                self.reporter.error(f"parameter '{param.name}' has no default: give it with --param "
                                    f"{param.name}=VALUE", param.span)
        for name in overrides:
            if self.task.param(name) is None:
                self.reporter.unknown("parameter", name, self.task.span, [p.name for p in self.task.params])
        self.reporter.raise_if_errors()
        return values

    def _evaluate_static(self, expr: ast.Expr, params: Mapping[str, Any]) -> Any:
        folded = literal(expr)
        if folded is not NOT_LITERAL:
            return folded
        return evaluate(expr, _StaticEnvironment(params, self.static_scope))

    def static(self, expr: ast.Expr | None, what: str) -> Any:
        """Value of ``expr`` from the parameters alone (None and a diagnostic when it needs more)."""
        if expr is None:
            return None
        try:
            return self._evaluate_static(expr, self.params)
        except (_NotStatic, MarkerNotVisible, KeyError) as error:
            self.reporter.error(f"{what} must be known before the run ({error})", expr.span)
        except UserError as error:
            self.reporter.error(f"{what}: {error.message}", expr.span)
        return None

    def value(self, expr: ast.Expr | None) -> Value | None:
        """A run-time :data:`Value` for ``expr`` in the current subtree scope."""
        if expr is None:
            return None
        folded = literal(expr)
        if folded is not NOT_LITERAL:
            return nodes.constant(folded)
        scopes, entries = self.scopes, self.entries if self.entries.parent is not None else None
        if not scopes:
            return lambda env: evaluate(expr, env)

        def scoped_value(env: Environment) -> Any:
            env = env.root()
            for scope in scopes:
                env = env.scoped(scope)
            env.entries = entries
            return evaluate(expr, env)

        return scoped_value

    def shown_arguments(self) -> dict[str, str]:
        """The current subtree's arguments known before the run, as text for node labels (``m`` -> ``box``)."""
        return {name: f"{value:g}" if isinstance(value, int | float) else value
                for name, value in self.static_scope.items()
                if isinstance(value, str | int | float) and not isinstance(value, bool)}

    def count(self, expr: ast.Expr | None, what: str, span, minimum: int = 1) -> int:
        value = self.static(expr, what)
        if value is None:
            return minimum
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not float(value).is_integer() \
                or value < minimum:
            self.reporter.error(f"{what} must be an integer >= {minimum}, got {value!r}", span)
            return minimum
        return int(value)

    # --- tree nodes ---------------------------------------------------------------------------------------
    def node(self, node: ast.TreeNode | None) -> py_trees.behaviour.Behaviour:
        if node is None:  # only in an invalid tree: reported by validation already
            self.reporter.error("missing child", None)
            return py_trees.behaviours.Failure("missing")
        behaviour = self._plain_node(node)
        hooks = [h for h in node.hooks if h.kind not in ast.ANNOTATIONS]
        if hooks:
            behaviour = self._hooked(node, hooks, behaviour)
        for mark in node.hooks:
            if mark.kind == "break":   # read by skilldsl.runtime.control (a live run, --break-all-marked)
                behaviour.breakpoint = mark.when
        return behaviour

    def _hooked(self, node: ast.TreeNode, hooks: list[ast.Hook], behaviour) -> nodes.Hooked:
        """``behaviour`` under its pre-conditions and post-actions (see :mod:`skilldsl.nodes.hooks`)."""
        pre = {h.kind: self.value(h.condition) for h in hooks if h.condition is not None}
        post = {h.kind: [(self.entry_key(o.name, o.span), self.value(o.value)) for o in h.assignments]
                for h in hooks if h.condition is None}
        label = "; ".join(hook_label(h, self.shown_arguments()) for h in hooks)
        types = self.types_of(key for assignments in post.values() for key, _ in assignments)
        return nodes.Hooked(label, behaviour, pre, post, source=str(node.span) if node.span else None, types=types)

    def _plain_node(self, node: ast.TreeNode) -> py_trees.behaviour.Behaviour:
        kind = kind_of_node(node)
        compile_node = compiler_of(kind) if kind is not None else None
        if compile_node is None:
            self.reporter.error(f"'{type(node).__name__}' nodes are not supported by this interpreter", node.span)
            return py_trees.behaviours.Failure("unsupported")
        return compile_node(self, node)

    def children(self, node: ast.Composite) -> list[py_trees.behaviour.Behaviour]:
        return [self.node(child) for child in node.children]

    def _sequence(self, node: ast.Sequence):
        return py_trees.composites.Sequence(node.name or "sequence", memory=node.memory,
                                            children=self.children(node))

    def _fallback(self, node: ast.Fallback):
        children = self.children(node)
        for child in children:  # a skipped child lets the fallback try the next one
            if isinstance(child, nodes.Hooked):
                child.skip_status = py_trees.common.Status.FAILURE
        return py_trees.composites.Selector(node.name or "fallback", memory=node.memory, children=children)

    def _switch(self, node: ast.Switch):
        children = self.children(node)
        shown = self.shown_arguments()
        cases = ", ".join([*(describe(c, shown) for c in node.cases), *(["default"] if node.default else [])])
        label = f"switch {describe(node.variable, shown)}: {cases}"
        return nodes.Switch(label, self.value(node.variable), [self.value(c) for c in node.cases], children,
                            source=str(node.span) if node.span else None)

    def _parallel(self, node: ast.Parallel):
        name, children = node.name or "parallel", self.children(node)
        if node.policy == "all":  # py_trees' SuccessOnAll, with conditions re-evaluated at every tick
            return nodes.ThresholdParallel(name, nodes.SuccessOnAll(len(children)), children)
        if node.policy == "one":
            return nodes.ThresholdParallel(name, nodes.SuccessOnOne(len(children)), children)
        success = self.count(node.success, "parallel success threshold", node.span)
        failure = None if node.failure is None else self.count(node.failure, "parallel failure threshold",
                                                                node.span)
        if success > len(children):
            self.reporter.error(f"success threshold {success} exceeds the {len(children)} children", node.span)
            success = max(1, len(children))
        return nodes.ThresholdParallel(name, nodes.SuccessOnThreshold(success, failure), children)

    def _guard(self, node: ast.Guard):
        return py_trees.composites.Sequence("guard", memory=False,
                                            children=[self.node(node.condition), self.node(node.child)])

    def _subtreecall(self, node: ast.SubtreeCall):
        subtree = self.task.subtree(node.subtree)
        if subtree is None or subtree.body is None:
            self.reporter.error(f"unknown subtree '{node.subtree}'", node.span)
            return py_trees.behaviours.Failure(node.subtree)
        if any(s.get("__subtree__") == node.subtree for s in self.scopes):
            self.reporter.error(f"subtree '{node.subtree}' instantiates itself", node.span)
            return py_trees.behaviours.Failure(node.subtree)
        args = {option.name: option.value for option in node.args}
        scope: dict[str, Any] = {"__subtree__": node.subtree}
        static_scope: dict[str, Any] = {}
        for param in (p for p in subtree.params if p.port is None):
            expr = args.get(param.name, param.default)
            if expr is None:
                self.reporter.error(f"subtree '{node.subtree}' needs argument '{param.name}'", node.span)
                continue
            scope[param.name] = self.value(expr)
            try:
                static_scope[param.name] = self._evaluate_static(expr, self.params)
            except (_NotStatic, MarkerNotVisible, KeyError, UserError):
                static_scope[param.name] = _RUN_TIME
        outer, outer_static, outer_entries = self.scopes, self.static_scope, self.entries
        entries = self.instance_entries(subtree, args) if subtree.scoped else outer_entries
        self.scopes, self.static_scope, self.entries = (*outer, scope), static_scope, entries
        try:
            body = self.node(subtree.body)
        finally:
            self.scopes, self.static_scope, self.entries = outer, outer_static, outer_entries
        if isinstance(subtree.body, ast.Composite) and subtree.body.name is None:
            body.name = node.subtree  # the instance shows under the subtree's name in displays and traces
        return body


def _registry(task: ast.Task, actions, predicates) -> tuple[dict[str, Callable], dict[str, Callable]]:
    """User-registered actions (name -> ActionSpec or factory) and conditions (name -> function(env, *args)):
    the given ones, else those :mod:`skilldsl.lang.registry` has for ``task`` (the program's and its plugins')."""
    imported = registry.plugins_of(task)
    if actions is None:
        actions = registry.actions(imported)
    if predicates is None:
        specs = registry.conditions(imported)
        predicates = {name: spec.function for name, spec in specs.items() if spec.function is not None}
    return dict(actions), dict(predicates)


for _keyword, _compile in {
    "sequence": Compiler._sequence, "fallback": Compiler._fallback, "parallel": Compiler._parallel,
    "switch": Compiler._switch, "guard": Compiler._guard, "learn": compile_learn, "condition": Compiler._condition,
    "skill": Compiler._skillcall, "gripper": Compiler._gripper, "home": Compiler._movehome, "wait": Compiler._wait,
    "look": Compiler._look, "set": Compiler._setblackboard, "predict": compile_predict,
    "action": Compiler._actioncall, "subtree": Compiler._subtreecall,
}.items():
    set_compiler(_keyword, _compile)
