"""Tree nodes of the raw document -> AST tree nodes (one function per node kind)."""

from __future__ import annotations

from skilldsl.lang import ast, kinds
from skilldsl.lang.raw import Entry, RawList, RawMap, RawScalar, span_of

MODES = {"memory": True, "reactive": False}
_CALL_FIELDS = ("goal", "start")
#: Options every node kind accepts: its pre-conditions and post-actions, YAML key -> hook kind. The leading
#: underscore (BehaviorTree.CPP's ``_skipIf`` ...) keeps them apart from call arguments.
HOOK_OPTIONS = {f"_{kind}": kind for kind in ast.HOOK_KINDS}


def build_node(b, kind: Entry, options: dict[str, Entry], span, depth: int) -> ast.TreeNode | None:
    """Build the node whose kind entry is ``kind``; ``b`` is the :class:`~skilldsl.lang.build.Builder`.
    Decorator-shaped kinds (:mod:`skilldsl.lang.kinds`) are built from their declaration."""
    return _BUILDERS.get(kind.key, _decorator)(b, kind, options, span, depth)


def build_hooks(b, entries: dict[str, Entry]) -> tuple[ast.Hook, ...]:
    """The pre-conditions and post-actions written as ``_skip_if: ...`` (``@skip_if(...)``) on a node, in the
    order of :data:`ast.HOOK_KINDS`; unknown ones are reported."""
    hooks = []
    for key, e in entries.items():
        kind = HOOK_OPTIONS.get(key)
        if kind is None:
            b.r.unknown("pre- or post-condition", key, e.key_span, HOOK_OPTIONS)
        elif kind in ast.PRE_CONDITIONS:
            hooks.append(_pre_condition(b, kind, e))
        elif kind in ast.ANNOTATIONS:
            hooks.append(_breakpoint(b, kind, e))
        else:
            hooks.append(_post_action(b, kind, e))
    return tuple(sorted((h for h in hooks if h is not None), key=lambda h: ast.HOOK_KINDS.index(h.kind)))


def _pre_condition(b, kind: str, e: Entry) -> ast.Hook | None:
    if isinstance(e.value, RawMap):
        b.r.error(f"{kind} takes a condition, not assignments", span_of(e.value), f"@{kind}(bb.done)")
        return None
    if _none(e.value):
        b.r.error(f"{kind} needs a condition", e.key_span)
        return None
    condition = b.expr(e.value, f"the condition of {kind}")
    return ast.Hook(kind, condition, span=e.key_span) if condition is not None else None


def _breakpoint(b, kind: str, e: Entry) -> ast.Hook | None:
    """``@break`` (YAML ``_break: before``, or empty) and ``@break(after)`` (``_break: after``)."""
    raw = e.value
    when = raw.name if isinstance(raw, ast.Name) else None if _none(raw) else getattr(raw, "value", raw)
    when = "before" if when is None else when
    if when not in ast.BREAK_WHEN:
        b.r.error(f"{kind} takes {' or '.join(ast.BREAK_WHEN)}", span_of(raw) or e.key_span,
                  "@break or @break(after) in a .task file, _break: before or _break: after in YAML")
        return None
    return ast.Hook(kind, when=when, span=e.key_span)


def _post_action(b, kind: str, e: Entry) -> ast.Hook | None:
    if not isinstance(e.value, RawMap) or not e.value.entries:
        b.r.error(f"{kind} takes blackboard assignments", span_of(e.value) or e.key_span,
                  f"@{kind}(bb.done = true) in a .task file, {{_{kind}: {{done: true}}}} in YAML")
        return None
    assignments = []
    for entry in e.value.entries:
        if b.valid_key(entry, "a blackboard variable"):
            value = b.expr(entry.value, f"the value of bb.{entry.key}")
            if value is not None:
                assignments.append(ast.Option(entry.key, value, span=entry.key_span))
    return ast.Hook(kind, assignments=tuple(assignments), span=e.key_span) if assignments else None


def _none(raw) -> bool:
    return raw is None or (isinstance(raw, RawScalar) and raw.value is None)


def _children(b, options, depth) -> tuple[ast.TreeNode, ...]:
    if "children" not in options:
        return ()
    raw = options["children"].value
    items = raw.items if isinstance(raw, RawList) else None
    if items is None:
        b.r.error("children must be a list of nodes", span_of(raw))
        return ()
    nodes = [b.node(item, depth + 1) for item in items]
    return tuple(n for n in nodes if n is not None)


def _label(b, options) -> str | None:
    return b.text(options["name"].value, "a node name") if "name" in options else None


def _composite(b, kind, options, span, depth):
    mode = None if _none(kind.value) else b.name(kind.value, f"the mode of a {kind.key}")
    if mode is None:
        b.r.error(f"{kind.key} needs its semantics: memory or reactive", kind.key_span,
                  f"write '{kind.key} memory' (resume the running child) or '{kind.key} reactive' (re-tick all)")
    elif mode not in MODES:
        b.r.unknown(f"{kind.key} mode", mode, span_of(kind.value), MODES)
    return kinds.get(kind.key).node(children=_children(b, options, depth), name=_label(b, options),
                                memory=mode != "reactive", span=span)


def _parallel(b, kind, options, span, depth):
    policy = None if _none(kind.value) else b.name(kind.value, "a parallel policy")
    if policy is None:
        b.r.error("parallel needs a policy: all, one or threshold", kind.key_span)
        policy = "all"
    elif policy not in ast.PARALLEL_POLICIES:
        b.r.unknown("parallel policy", policy, span_of(kind.value), ast.PARALLEL_POLICIES)
    success = b.expr(options["success"].value, "success") if "success" in options else None
    failure = b.expr(options["failure"].value, "failure") if "failure" in options else None
    return ast.Parallel(children=_children(b, options, depth), name=_label(b, options), policy=policy,
                        success=success, failure=failure, span=span)


def _switch(b, kind, options, span, depth):
    """``switch: EXPR`` with ``cases: [{case: EXPR, child: NODE}, ...]`` and an optional ``default: NODE``."""
    variable = None
    if _none(kind.value):
        b.r.error("switch needs a value to switch on", kind.key_span, "switch(bb.mode) { case(1) { ... } }")
    else:
        variable = b.expr(kind.value, "the value of switch")
    cases, children = [], []
    raw = options["cases"].value if "cases" in options else None
    for item in b.items(raw, "cases"):
        entries = {e.key: e for e in item.entries} if isinstance(item, RawMap) else None
        if entries is None or "case" not in entries:
            b.r.error("a case is a mapping {case: VALUE, child: NODE}", span_of(item))
            continue
        b.check_keys(item, ("case", "child"), "a case")
        value = b.expr(entries["case"].value, "the value of a case")
        child = b.node(entries["child"].value, depth + 1) if "child" in entries else None
        if "child" not in entries:
            b.r.error("case has no child", entries["case"].key_span)
        if value is not None and child is not None:
            cases.append(value)
            children.append(child)
    if not cases and raw is None:
        b.r.error("switch needs at least one case", kind.key_span)
    if "default" in options:
        default = b.node(options["default"].value, depth + 1)
        children += [default] if default is not None else []
    return ast.Switch(children=tuple(children), variable=variable, cases=tuple(cases), span=span)


def _child(b, kind, options, depth, value_is_child=False) -> ast.TreeNode | None:
    raws = []
    if value_is_child and isinstance(kind.value, RawMap):
        raws.append(kind.value)
    if "child" in options:
        raws.append(options["child"].value)
    if "children" in options:
        raw = options["children"].value
        raws.extend(raw.items if isinstance(raw, RawList) else [raw])
    if len(raws) > 1:
        b.r.error(f"{kind.key} takes exactly one child, not {len(raws)}", span_of(raws[1]),
                  "wrap the children in a sequence or fallback")
    return b.node(raws[0], depth + 1) if raws else None


def _decorator(b, kind, options, span, depth):
    declared = kinds.get(kind.key)
    argument = declared.argument
    if argument is None:
        if not _none(kind.value) and not isinstance(kind.value, RawMap):
            b.r.error(f"{kind.key} takes no argument", span_of(kind.value))
        child = _child(b, kind, options, depth, value_is_child=True) if declared.children == "one" else None
        return declared.node(child=child, span=span) if declared.children == "one" else declared.node(span=span)
    value = None
    if _none(kind.value):
        what = {"seconds": "seconds", "count": "a number of times"}.get(argument.type, "an argument")
        b.r.error(f"{kind.key} needs {what}{' (or forever)' if argument.forever else ''}", kind.key_span)
    else:
        value = b.expr(kind.value, f"the argument of {kind.key}")
    fields = {"child": _child(b, kind, options, depth)} if declared.children == "one" else {}
    if argument.forever and isinstance(value, ast.Name) and value.name == "forever":
        return declared.node(**fields, forever=True, span=span)
    return declared.node(**fields, **{argument.field: value}, span=span)


def _guard(b, kind, options, span, depth):
    condition = None
    if isinstance(kind.value, RawMap):
        condition = b.node(kind.value, depth + 1)
    elif _none(kind.value):
        b.r.error("guard needs a condition", kind.key_span, "guard(marker_visible(box)) { ... }")
    else:
        expr = b.expr(kind.value, "a guard condition")
        condition = ast.Condition(expr, span=expr.span) if expr is not None else None
    return ast.Guard(child=_child(b, kind, options, depth), condition=condition, span=span)


def _learn(b, kind, options, span, depth):
    policy = b.name(kind.value, "the policy of learn") if not _none(kind.value) else None
    if policy is None:
        b.r.error("learn needs a policy name", kind.key_span)
    relabel = "none"
    if "relabel" in options:
        relabel = b.name(options["relabel"].value, "relabel") or "none"
        if relabel not in ast.RELABEL_MODES:
            b.r.unknown("relabel mode", relabel, span_of(options["relabel"].value), ast.RELABEL_MODES)
    point = b.expr(options["point"].value, "point") if "point" in options else None
    return ast.Learn(child=_child(b, kind, options, depth), policy=policy or "", relabel=relabel, point=point,
                     span=span)


def _condition(b, kind, options, span, depth):
    expr = b.expr(kind.value, "a condition") if not _none(kind.value) else None
    if expr is None:
        if _none(kind.value):
            b.r.error("condition needs an expression", kind.key_span)
        return None
    return ast.Condition(expr, span=span)


def _args(b, options, what) -> tuple[ast.Option, ...]:
    out = []
    for key, e in options.items():
        if not b.valid_key(e, f"an argument of {what}"):
            continue
        value = b.expr(e.value, f"argument '{key}' of {what}")
        if value is not None:
            out.append(ast.Option(key, value, span=e.key_span))
    return tuple(out)


def _named(b, kind, what):
    name = None if _none(kind.value) else b.name(kind.value, what)
    if name is None and _none(kind.value):
        b.r.error(f"{kind.key} needs {what}", kind.key_span)
    return name


def _skill(b, kind, options, span, depth):
    name = _named(b, kind, "a skill name")
    fields = {k: b.expr(options[k].value, k) for k in _CALL_FIELDS if k in options}
    params = _args(b, {k: v for k, v in options.items() if k not in _CALL_FIELDS}, f"skill '{name}'")
    if name is None:
        return None
    return ast.SkillCall(name, fields.get("goal"), fields.get("start"), params, span=span)


def _gripper(b, kind, options, span, depth):
    command = _named(b, kind, "a command (open or close)")
    if command is not None and command not in ast.GRIPPER_COMMANDS:
        b.r.unknown("gripper command", command, span_of(kind.value), ast.GRIPPER_COMMANDS)
    return ast.Gripper(command or "open", span=span)


def _home(b, kind, options, span, depth):
    if not _none(kind.value):
        b.r.error("home takes no value; write its duration as an option", span_of(kind.value))
    duration = b.expr(options["duration"].value, "duration") if "duration" in options else None
    return ast.MoveHome(duration, span=span)


def _wait(b, kind, options, span, depth):
    if _none(kind.value):
        b.r.error("wait needs a duration in seconds", kind.key_span)
        return None
    seconds = b.expr(kind.value, "the duration of wait")
    return ast.Wait(seconds, span=span) if seconds is not None else None


def _look(b, kind, options, span, depth):
    markers = [b.expr(item, "a marker") for item in b.items(kind.value, "look")]
    return ast.Look(tuple(m for m in markers if m is not None), span=span)


def _set(b, kind, options, span, depth):
    raw, key = kind.value, None
    if isinstance(raw, RawMap):
        return _set_several(b, kind, options, span)
    if _none(raw):
        b.r.error("set needs a blackboard variable", kind.key_span)
    else:
        if isinstance(raw, RawScalar) and isinstance(raw.value, str) and raw.value.startswith("bb."):
            raw = RawScalar(raw.value[3:], raw.span)
        key = b.name(raw, "a blackboard variable")
    if "value" not in options:
        b.r.error("set needs a value", kind.key_span)
        return None
    value = b.expr(options["value"].value, "the value of set")
    if key is None or value is None:
        return None
    return ast.SetBlackboard(key, value, span=span)


def _set_several(b, kind, options, span):
    """``set: {a: 1, b: bb.a + 1}`` (``set bb.a = 1, bb.b = bb.a + 1``): assignments in order."""
    if "value" in options:
        b.r.error("set with several assignments takes no 'value'", options["value"].key_span)
    assignments = []
    for e in kind.value.entries:
        if not b.valid_key(e, "a blackboard variable"):
            continue
        value = b.expr(e.value, f"the value of bb.{e.key}")
        if value is not None:
            assignments.append(ast.Option(e.key, value, span=e.key_span))
    if not assignments:
        if not kind.value.entries:
            b.r.error("set needs a blackboard variable", kind.key_span)
        return None
    first, *more = assignments
    return ast.SetBlackboard(first.name, first.value, tuple(more), span=span)


def _predict(b, kind, options, span, depth):
    name = _named(b, kind, "a policy name")
    return ast.Predict(name, span=span) if name else None


def _action(b, kind, options, span, depth):
    name = _named(b, kind, "an action name")
    return ast.ActionCall(name, _args(b, options, f"action '{name}'"), span=span) if name else None


def _subtree(b, kind, options, span, depth):
    name = _named(b, kind, "a subtree name")
    return ast.SubtreeCall(name, _args(b, options, f"subtree '{name}'"), span=span) if name else None


_BUILDERS = {
    "sequence": _composite, "fallback": _composite, "parallel": _parallel, "switch": _switch,
    "guard": _guard, "learn": _learn, "condition": _condition, "skill": _skill, "gripper": _gripper,
    "home": _home, "wait": _wait, "look": _look, "set": _set, "predict": _predict, "action": _action,
    "subtree": _subtree,
}
