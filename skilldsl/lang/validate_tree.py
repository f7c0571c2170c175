"""Validation of the behaviour tree and subtrees: node arguments, child counts, calls, cycles, reactivity."""

from __future__ import annotations

from skilldsl.encoders.params import encoder_spec, known_encoder
from skilldsl.errors import UserError
from skilldsl.files.limits import MAX_DT, MAX_DURATION, MIN_DT
from skilldsl.hyperparameters import Param, check
from skilldsl.lang import ast
from skilldsl.lang.errors import Reporter
from skilldsl.lang.expressions import ANY, Scope, TypeChecker
from skilldsl.lang.format_expr import format_expr
from skilldsl.lang.kinds import NodeKind, kind_of, kind_of_node, node_kinds
from skilldsl.lang.registry import ActionSpec
from skilldsl.lang.units import parameter_dimensions

#: per-call timing parameters of skills: (low, high) [s]
_TIMING_BOUNDS = {"duration": (0.0, MAX_DURATION), "dt": (MIN_DT, MAX_DT)}
#: the types of the per-call parameters that take more than a number, a vector or a list
_CALL_TYPES = {"tolerance": "vector|list|bool", "contact": "number|bool"}
#: units of a constant per-call parameter, and whether it needs one
_CALL_UNITS = {"contact": (("N",), False)}


def check_call_value(option: ast.Option, checker: TypeChecker, reporter: Reporter) -> None:
    """The type of a skill's per-call parameter (a call's or a declaration's ``params``), and its units:
    ``tolerance = (5 mm, 3 deg)`` is a length and an angle, ``contact = 10 N`` a force."""
    if option.name == "tolerance" and isinstance(option.value, ast.Vector | ast.ListExpr):
        _tolerance(option.value, checker, reporter)
        return
    checker.check(option.value, _CALL_TYPES.get(option.name, "number|vector|list"), f"skill parameter '{option.name}'")
    units = _CALL_UNITS.get(option.name)
    value = option.value
    if units is not None and isinstance(value, ast.Number) and value.unit is not None and value.unit not in units[0]:
        reporter.error(f"skill parameter '{option.name}' takes {' or '.join(units[0])}, not {value.unit}", value.span)


def _tolerance(value: ast.Vector | ast.ListExpr, checker: TypeChecker, reporter: Reporter) -> None:
    if len(value.items) != 2:
        reporter.error(f"skill parameter 'tolerance' is (position, angle), such as (5 mm, 3 deg), not "
                       f"{len(value.items)} values", value.span)
        return
    position, angle = value.items
    for item, units, what in ((position, ("m", "cm", "mm"), "position"), (angle, ("deg", "rad"), "angle")):
        checker.check(item, "number", f"the {what} of 'tolerance'")
        if not isinstance(item, ast.Number):
            continue
        if what == "angle" and item.unit is None:
            reporter.error("the angle of 'tolerance' needs a unit", item.span, f"write {item.value} deg (or rad)")
        elif item.unit is not None and item.unit not in units:
            reporter.error(f"the {what} of 'tolerance' takes {' or '.join(units)}, not {item.unit}", item.span)
        elif not item.si > 0:
            reporter.error(f"the {what} of 'tolerance' must be positive, got {format_expr(item)}", item.span)


def check_call_range(param: Param, option: ast.Option, reporter: Reporter) -> None:
    """A constant per-call parameter outside its declared range (``temporal_scale = 3``)."""
    value = option.value
    if isinstance(value, ast.Number) and {"int", "float"} & set(param.kinds):
        constant = value.value if value.unit is None else value.si
    elif isinstance(value, ast.Bool):
        constant = value.value
    else:
        return
    try:
        check("", param, constant)
    except UserError as error:
        reporter.error(f"skill parameter {error.message}", option.value.span)


class TreeValidator:
    """Checks tree nodes against the task's declarations and the registered actions."""

    def __init__(self, task: ast.Task, scope: Scope, reporter: Reporter, registered: dict[str, ActionSpec]):
        self.task, self.scope, self.r, self.actions = task, scope, reporter, registered
        self.calls: dict[str, list[ast.SubtreeCall]] = {}  # subtree name -> the calls in its body
        self._current: str | None = None
        self._long: dict[int, bool] = {}
        self.encoders: dict[str, str] = {}  # skill name -> the encoder it uses (declared or the folder's)
        #: encoder name -> the per-call parameters its skills accept (None: unknown encoder), from validate

    # ------------------------------------------------------------------------------- entry points
    def subtree(self, subtree: ast.Subtree) -> None:
        params = dict(self.scope.params)
        checker = TypeChecker(self.scope, self.r)
        seen = set()
        for p in subtree.params:
            if p.name in seen:
                self.r.error(f"duplicate parameter '{p.name}' of subtree '{subtree.name}'", p.span)
            if p.name in node_kinds():
                self.r.error(f"'{p.name}' is a node keyword and cannot name a subtree parameter", p.span)
            seen.add(p.name)
            if p.port in ("out", "inout") and p.default is not None:
                self.r.error(f"{p.port} port '{p.name}' takes no default: the call connects it to an entry",
                             p.default.span)
            elif p.default is not None and p.type:
                checker.check(p.default, p.type, f"the default of {'port' if p.port else 'parameter'} '{p.name}'")
            if p.type and p.port is None:
                params[p.name] = p.type
        self._current = subtree.name
        self.calls.setdefault(subtree.name, [])
        if subtree.body is None:
            self.r.error(f"subtree '{subtree.name}' has no tree", subtree.span)
        else:
            own = {p.name for p in subtree.params}
            defaults = {name: d for name, d in self.scope.defaults.items() if name not in own}
            dims = parameter_dimensions([p for p in subtree.params if p.port is None], self.scope.dimensions)
            entries = {p.name: p.type for p in subtree.ports if p.type} if subtree.scoped else {}
            self.check(subtree.body, Scope(params, self.scope.markers, self.scope.predicates, defaults,
                                           self.scope.registry_complete, dims, entries))
        self._current = None

    def check(self, root: ast.TreeNode, scope: Scope) -> None:
        """Check ``root`` and everything below it (iteratively: deep trees cannot overflow the stack)."""
        checker = TypeChecker(scope, self.r)
        stack = [root]
        while stack:
            node = stack.pop()
            kind = kind_of_node(node)
            if kind is not None and kind.generic:
                self._declared(node, kind, checker)
            else:
                getattr(self, "_" + kind_of(node), self._leaf)(node, checker)
            for hook in node.hooks:
                self._hook(hook, checker)
            stack.extend(reversed([c for c in node.children_nodes() if isinstance(c, ast.TreeNode)]))

    def subtree_cycles(self) -> bool:
        """Report each cycle of subtrees calling each other once, at a call that closes it; whether any."""
        state: dict[str, int] = {}  # 1 = on the current path, 2 = done
        found = []

        def visit(name: str, path: list[str]) -> None:
            state[name] = 1
            for call in self.calls.get(name, []):
                if state.get(call.subtree) == 1:
                    cycle = " -> ".join([*path[path.index(call.subtree):], call.subtree])
                    self.r.error(f"subtrees call each other in a cycle: {cycle}", call.span)
                    found.append(cycle)
                elif call.subtree in self.calls and state.get(call.subtree) is None:
                    visit(call.subtree, [*path, call.subtree])
            state[name] = 2

        for name in list(self.calls):
            if state.get(name) is None:
                visit(name, [name])
        return bool(found)

    # ----------------------------------------------------------------------------------- nodes
    def _missing(self, message: str, node: ast.TreeNode) -> None:
        """A structural error, unless one was reported inside the node already (its cause)."""
        if not self.r.reported_within(node.span):
            self.r.error(message, node.span)

    def _composite(self, node: ast.Composite, checker: TypeChecker) -> None:
        kind = kind_of(node)
        if not node.children:
            self._missing(f"{kind} has no children", node)
        reactive = (isinstance(node, ast.Sequence | ast.Fallback) and not node.memory)
        if reactive or isinstance(node, ast.Parallel):
            long = [c for c in node.children if self.long_running(c)]
            if len(long) > 1 and reactive:
                self.r.error(
                    f"reactive {kind} has {len(long)} long-running children (e.g. {kind_of(long[0])} at "
                    f"{long[0].span}); a reactive composite re-ticks them every tick",
                    long[1].span, f"use '{kind} memory', or move all but one long-running action out")

    _sequence = _fallback = _composite

    def _parallel(self, node: ast.Parallel, checker: TypeChecker) -> None:
        self._composite(node, checker)
        if node.policy == "threshold":
            if node.success is None and node.failure is None:
                self.r.error("parallel threshold needs success = N and/or failure = N", node.span)
            for value, what in ((node.success, "success"), (node.failure, "failure")):
                if value is not None:
                    self._count(value, checker, f"parallel {what} threshold", len(node.children))
        else:
            for value in (node.success, node.failure):
                if value is not None:
                    self.r.error(f"thresholds only apply to 'parallel threshold', not '{node.policy}'",
                                 value.span)

    def _switch(self, node: ast.Switch, checker: TypeChecker) -> None:
        """Each case must be of the switched value's type (when it is known) and differ from the others."""
        kind = checker.infer(node.variable) if node.variable is not None else None
        seen: dict[str, ast.Expr] = {}
        for case in node.cases:
            if kind is not None and kind != ANY:
                checker.check(case, kind, "a case")
            else:
                checker.infer(case)
            text = format_expr(case)
            if text in seen:
                self.r.error(f"case {text} is already handled at {seen[text].span}", case.span)
            seen.setdefault(text, case)

    def _count(self, expr: ast.Expr, checker: TypeChecker, what: str, most: int | None = None) -> None:
        if checker.check(expr, "number", what) != "number":
            return
        if isinstance(expr, ast.Number):
            value, unit = expr.value, expr.unit
        else:  # a parameter or an expression of parameters: its value is known from the defaults
            value, unit = self._constant(expr, checker), None
            if not isinstance(value, int | float) or isinstance(value, bool):
                return
            value = int(value) if float(value).is_integer() else value
        if unit is not None or value != int(value) or value < 1:
            self.r.error(f"{what} must be a whole number of at least 1, not {value}", expr.span)
        elif most is not None and value > most:
            self.r.error(f"{what} {value} is more than the {most} children", expr.span)

    def _constant(self, expr: ast.Expr, checker: TypeChecker):
        """The value of ``expr`` known before the run, or None."""
        from skilldsl.lang.constants import NotConstant, constant_value

        try:
            return constant_value(expr, checker.scope.defaults)
        except (NotConstant, UserError):
            return None

    def _decorator(self, node: ast.Decorator, checker: TypeChecker) -> None:
        if node.child is None:
            self._missing(f"{kind_of(node)} has no child", node)

    def _declared(self, node: ast.TreeNode, kind: NodeKind, checker: TypeChecker) -> None:
        """A decorator-shaped kind, checked from its declaration: its child, the type of its argument."""
        if kind.children == "one":
            self._decorator(node, checker)
        argument = kind.argument
        value = getattr(node, argument.field) if argument is not None else None
        if argument is None:
            pass
        elif value is None and not (argument.forever and node.forever):
            needs = {"seconds": "seconds", "count": "a number of times"}.get(argument.type, "an argument")
            self._missing(f"{kind.keyword} needs {needs}{' (or forever)' if argument.forever else ''}", node)
        elif value is not None and argument.type == "count":
            self._count(value, checker, argument.what or f"the count of {kind.keyword}")
        elif value is not None and argument.type == "seconds":
            self._seconds(value, checker, argument.what or f"the argument of {kind.keyword}", argument.positive)
        elif value is not None:
            checker.infer(value)
        if kind.check is not None and (argument is None or value is not None):
            kind.check(self, node, checker)

    def _seconds(self, expr, checker, what, positive: bool = False) -> None:
        checker.check(expr, "number", what)
        if not isinstance(expr, ast.Number):
            checker.check_dimension(expr, "time", what)
        if isinstance(expr, ast.Number):
            if expr.unit not in (None, "s", "ms"):
                self.r.error(f"{what} is a time: use s or ms, not {expr.unit}", expr.span)
            elif expr.value <= 0 and positive:
                self.r.error(f"{what} must be positive", expr.span)
            elif expr.value < 0:
                self.r.error(f"{what} cannot be negative", expr.span)

    def _guard(self, node: ast.Guard, checker) -> None:
        if node.condition is None:
            self._missing("guard has no condition", node)
        elif self.long_running(node.condition):
            self.r.error("a guard's condition must not be a long-running action", node.condition.span)
        self._decorator(node, checker)

    def _hook(self, hook: ast.Hook, checker: TypeChecker) -> None:
        """A pre-condition is a boolean; a post-action's assignments are typed as ``set``'s."""
        if hook.condition is not None:
            checker.check(hook.condition, "bool", f"the condition of {hook.kind}")
        for option in hook.assignments:
            checker.infer(option.value)

    def _learn(self, node: ast.Learn, checker) -> None:
        self._decorator(node, checker)
        self._policy_name(node.policy, node.span)
        if node.point is not None:
            checker.check(node.point, "vector", "the point of learn")
        if node.relabel == "success_offset" and node.point is None:
            self.r.error("relabel = success_offset needs point = <vector expression>", node.span)

    def _policy_name(self, name: str, span) -> None:
        if name and self.task.policy(name) is None:
            self.r.unknown("policy", name, span, [p.name for p in self.task.policies])

    def _leaf(self, node, checker) -> None:
        if isinstance(node, ast.Condition):
            checker.check(node.expr, "bool", "a condition")
        elif isinstance(node, ast.Look):
            for marker in node.markers:
                checker.check(marker, "marker", "what look looks for")
        elif isinstance(node, ast.SetBlackboard):
            checker.infer(node.value)
            for option in node.more:
                checker.infer(option.value)
        elif isinstance(node, ast.Predict):
            self._policy_name(node.policy, node.span)
        elif isinstance(node, ast.Gripper) and node.command not in ast.GRIPPER_COMMANDS \
                and not self.r.reported_within(node.span):
            self.r.unknown("gripper command", node.command, node.span, ast.GRIPPER_COMMANDS)

    def _skill(self, node: ast.SkillCall, checker) -> None:
        skill = self.task.skill(node.skill)
        if skill is None:
            self.r.unknown("skill", node.skill, node.span, [s.name for s in self.task.skills])
        if node.goal is None:
            self.r.error(f"skill '{node.skill}' needs a goal (goal = <pose>)", node.span)
        else:
            checker.check(node.goal, "pose", "the goal")
        if node.start is not None:
            checker.check(node.start, "pose", "the start")
        for option in node.params:
            if option.name == "duration":
                self._seconds(option.value, checker, "the duration of a skill")
            else:
                check_call_value(option, checker, self.r)
            if option.name in _TIMING_BOUNDS and isinstance(option.value, ast.Number):
                self._timing(option)
        encoder = self.encoders.get(node.skill) or (skill.encoder if skill is not None else None)
        if encoder is not None and known_encoder(encoder):
            accepted = encoder_spec(encoder).skill_call_params()
            for option in node.params:
                if option.name not in accepted:
                    self.r.unknown(f"parameter of skill '{node.skill}'", option.name, option.span, accepted)
                elif option.name not in _TIMING_BOUNDS:
                    check_call_range(accepted[option.name], option, self.r)

    def _timing(self, option: ast.Option) -> None:
        """A constant per-call ``duration`` or ``dt`` outside what a motion may be (skilldsl.files.limits)."""
        low, high = _TIMING_BOUNDS[option.name]
        value = option.value.si
        if option.name == "duration" and not 0 < value <= high:
            self.r.error(f"skill parameter 'duration' must be positive and at most {high:g} s, got {value:g} s",
                         option.value.span)
        if option.name == "dt" and not low <= value <= high:
            self.r.error(f"skill parameter 'dt' must be between {low:g} and {high:g} s, got {value:g} s",
                         option.value.span)

    def _home(self, node: ast.MoveHome, checker) -> None:
        if node.duration is not None:
            self._seconds(node.duration, checker, "the duration of home")

    def _wait(self, node: ast.Wait, checker) -> None:
        self._seconds(node.seconds, checker, "the duration of wait")

    def _action(self, node: ast.ActionCall, checker) -> None:
        spec = self.actions.get(node.action)
        if spec is None:
            if self.scope.registry_complete:
                self.r.unknown("action", node.action, node.span, self.actions)
            for option in node.args:
                checker.infer(option.value)
            return
        outputs = [o for o in node.args if o.name in spec.outputs]
        self._arguments(node, [o for o in node.args if o not in outputs],
                        {**spec.params, **spec.inputs, **spec.outputs}, set(spec.required), checker,
                        f"action '{node.action}'")
        for option in outputs:
            self._connected(option, spec.outputs[option.name], checker, f"output port '{option.name}'")

    def _subtree(self, node: ast.SubtreeCall, checker) -> None:
        if self._current is not None:
            self.calls.setdefault(self._current, []).append(node)
        subtree = self.task.subtree(node.subtree)
        if subtree is None:
            self.r.unknown("subtree", node.subtree, node.span, [s.name for s in self.task.subtrees])
            for option in node.args:
                checker.infer(option.value)
            return
        params = {p.name: p.type for p in subtree.params}
        required = {p.name for p in subtree.params if p.default is None and p.port in (None, "in")}
        connected = {p.name: p for p in subtree.ports if p.port != "in"}
        self._arguments(node, [o for o in node.args if o.name not in connected], params, required, checker,
                        f"subtree '{node.subtree}'")
        for option in node.args:
            if option.name in connected:
                port = connected[option.name]
                self._connected(option, port.type, checker, f"{port.port} port '{port.name}'")

    def _connected(self, option: ast.Option, port_type: str, checker, what: str) -> None:
        """An output port's argument: an entry of the caller's blackboard, of the port's type if declared."""
        if not isinstance(option.value, ast.Blackboard):
            self.r.error(f"{what} is connected to a blackboard entry, not a value", option.value.span,
                         f"{option.name} = bb.NAME")
            return
        entry = checker.infer(option.value)
        if port_type and entry not in (ANY, port_type):
            self.r.error(f"{what} is a {port_type}, but bb.{option.value.name} is a {entry}", option.value.span)

    def _arguments(self, node, args, params: dict[str, str], required: set[str], checker, what: str) -> None:
        given = set()
        for option in args:
            if option.name in given:
                self.r.error(f"argument '{option.name}' given twice", option.span)
            given.add(option.name)
            if option.name not in params:
                self.r.unknown(f"argument of {what}", option.name, option.span, params)
                checker.infer(option.value)
            else:
                checker.check(option.value, params[option.name] or None, f"argument '{option.name}'")
        missing = sorted(required - given)
        if missing:
            self.r.error(f"{what} needs argument{'s' if len(missing) > 1 else ''} {', '.join(missing)}", node.span)

    # ------------------------------------------------------------------------------- long-running
    def long_running(self, node: ast.TreeNode, visiting: frozenset[str] = frozenset()) -> bool:
        """Whether ``node`` may stay RUNNING over several ticks (contains a motion, a wait, a user action).
        Subtree bodies are looked into once each (cached by name; cycles are cut and reported elsewhere)."""
        key = id(node)
        if key in self._long:
            return self._long[key]
        result = False
        for n in node.walk():
            if isinstance(n, ast.ActionCall):
                spec = self.actions.get(n.action)
                result = spec is None or spec.long_running
            elif isinstance(n, ast.SubtreeCall) and n.subtree not in visiting:
                subtree = self.task.subtree(n.subtree)
                result = bool(subtree and subtree.body
                              and self.long_running(subtree.body, visiting | {n.subtree}))
            elif not isinstance(n, ast.SubtreeCall):
                kind = kind_of_node(n)
                result = kind is not None and kind.long_running
            if result:
                break
        self._long[key] = result
        return result
