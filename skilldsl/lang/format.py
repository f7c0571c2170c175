"""AST -> source text, in either syntax: ``to_task(task)`` and ``to_yaml(task)``.

Parsing the output gives back an equal AST (spans aside): ``parse(to_task(t)) == t``. Expressions are
printed with the fewest parentheses that keep their structure (:func:`format_expr`).
"""

from __future__ import annotations

from contextlib import contextmanager
from contextvars import ContextVar

import yaml

from skilldsl.lang import ast
from skilldsl.lang.build_nodes import DECORATORS
from skilldsl.lang.comments import Comments
from skilldsl.lang.syntax import quote

INDENT = "    "
#: the comments the printer running now writes (set by to_task and to_yaml)
_NOTES: ContextVar[Comments | None] = ContextVar("comments", default=None)


@contextmanager
def _writing(comments: Comments | None):
    """The comments to write while printing one task (none: an empty set)."""
    token = _NOTES.set(comments or Comments())
    try:
        yield _NOTES.get()
    finally:
        _NOTES.reset(token)


def _notes() -> Comments:
    return _NOTES.get() or Comments()
#: AST class -> keyword of every decorator (guard and learn aside)
DECORATOR_KEYWORDS = {cls: keyword for keyword, cls in DECORATORS.items()}

# ------------------------------------------------------------------------------------- expressions
_BINARY_LEVEL = {op: level for level, ops in enumerate(ast.BINARY_PRECEDENCE, start=1) for op in ops}
_NOT, _COMPARE, _UNARY, _POSTFIX, _ATOM = 3, 4, 7, 8, 9
_BINARY_LEVEL = {op: (level + 1 if level >= 3 else level) for op, level in _BINARY_LEVEL.items()}
# levels: or 1, and 2, not 3, comparisons 4, + - 5, * / 6, unary minus 7, postfix 8, atoms 9


def _number(value) -> str:
    if isinstance(value, bool):
        raise ValueError("a bool is not a number")
    if isinstance(value, int):
        return str(value)
    text = repr(float(value))
    if text in ("inf", "-inf", "nan"):
        raise ValueError(f"cannot write the number {text} in a task file")
    return text


def _level(e: ast.Expr) -> int:
    if isinstance(e, ast.Conditional):
        return 0
    if isinstance(e, ast.Binary):
        return _BINARY_LEVEL[e.op]
    if isinstance(e, ast.Unary):
        return _NOT if e.op == "not" else _UNARY
    if isinstance(e, ast.Number) and _negative(e.value):
        return _UNARY
    if isinstance(e, ast.Method | ast.Attribute):
        return _POSTFIX
    return _ATOM


def _negative(value) -> bool:
    return str(value).startswith("-")


def format_expr(e: ast.Expr, short: bool = False, names: dict[str, str] | None = None) -> str:
    """Source text of expression ``e`` (the same in both syntaxes). ``short`` abbreviates it for a node's
    label (numbers to 6 significant digits, method arguments to ``...``); ``names`` replaces names by text
    known when compiling (a subtree's arguments: ``m`` -> ``box``)."""
    return _Printer(short, names or {}).text(e)


class _Printer:
    def __init__(self, short: bool, names: dict[str, str]):
        self.short, self.names = short, names

    def text(self, e: ast.Expr) -> str:
        text = self.text
        if isinstance(e, ast.Number):
            number = f"{e.value:g}" if self.short else _number(e.value)
            return number + (f" {e.unit}" if e.unit else "")
        if isinstance(e, ast.String):
            return quote(e.value)
        if isinstance(e, ast.Bool):
            return "true" if e.value else "false"
        if isinstance(e, ast.Name):
            return self.names.get(e.name, e.name)
        if isinstance(e, ast.Blackboard):
            return f"bb.{e.name}"
        if isinstance(e, ast.Vector):
            return "(" + ", ".join(text(i) for i in e.items) + ")"
        if isinstance(e, ast.ListExpr):
            return "[" + ", ".join(text(i) for i in e.items) + "]"
        if isinstance(e, ast.Call):
            return f"{e.function}(" + ", ".join(text(a) for a in e.args) + ")"
        if isinstance(e, ast.Method):
            args = "..." if self.short and e.args else ", ".join(text(a) for a in e.args)
            return f"{self.receiver(e.receiver)}.{e.method}({args})"
        if isinstance(e, ast.Attribute):
            return f"{self.receiver(e.receiver)}.{e.name}"
        if isinstance(e, ast.Unary):
            if e.op == "not":
                return "not " + self.wrap(e.operand, _NOT)
            operand = e.operand
            # "-3" would read back as the literal -3: keep an explicit negation of a literal in parentheses.
            if isinstance(operand, ast.Number) and not _negative(operand.value):
                return f"-({text(operand)})"
            return "-" + self.wrap(operand, _UNARY)
        if isinstance(e, ast.Conditional):  # the branches are or-expressions; else-branches chain
            return f"{self.wrap(e.then, 1)} if {self.wrap(e.condition, 1)} else {self.wrap(e.otherwise, 0)}"
        if isinstance(e, ast.Binary):
            level = _BINARY_LEVEL[e.op]
            left_min, right_min = (level, level + 1) if level != _COMPARE else (level + 1, level + 1)
            return f"{self.wrap(e.left, left_min)} {e.op} {self.wrap(e.right, right_min)}"
        raise TypeError(f"not an expression: {e!r}")

    def wrap(self, e: ast.Expr, minimum: int) -> str:
        text = self.text(e)
        return text if _level(e) >= minimum else f"({text})"

    def receiver(self, e: ast.Expr) -> str:
        text = self.text(e)
        return f"({text})" if _level(e) < _POSTFIX or isinstance(e, ast.Number) else text


# -------------------------------------------------------------------------------------- .task text
def to_task(task: ast.Task, comments: Comments | None = None) -> str:
    """The task in the grammar syntax (``.task``), with ``comments`` (:func:`skilldsl.lang.comments.attach`)
    above the declarations and nodes they were written above."""
    with _writing(comments) as notes:
        blocks = _task_blocks(task, notes)
    head = [f"#{text}" for text in notes.head]
    text = "\n\n".join("\n".join(b) for b in blocks if b)
    return "\n".join([*head, text, *notes.rest()]) + "\n" if head or notes.above or notes.end else text + "\n"


def _task_blocks(task: ast.Task, notes: Comments) -> list[list[str]]:
    out: list[str] = []
    if task.name:
        out.append(f"task {task.name}")
    out += [line for i in task.includes for line in (*notes.take(i), f"include {quote(i.path)}")]
    out += [line for i in task.imports for line in (*notes.take(i), f"import {i.module}")]
    blocks: list[list[str]] = [out]
    if task.params:
        blocks.append([line for p in task.params for line in (*notes.take(p), f"param {_param(p)}")])
    if task.markers:
        blocks.append([line for m in task.markers
                       for line in (*notes.take(m), f"marker {m.name} = {m.marker_id}")])
    blocks += [[*notes.take(s), *_skill(s)] for s in task.skills]
    blocks += [[*notes.take(p), *_policy(p)] for p in task.policies]
    for subtree in task.subtrees:
        params = ", ".join(_param(p) for p in subtree.params)
        blocks.append([*notes.take(subtree), f"subtree {subtree.name}({params}) {{", *_body([subtree.body], 1),
                       "}"])
    if task.tree is not None:
        blocks.append(["tree {", *_node(task.tree, 1), "}"])
    return blocks


def _param(p: ast.Param) -> str:
    return f"{p.name}: {p.type}" + (f" = {format_expr(p.default)}" if p.default is not None else "")


def _options(options) -> str:
    return "{ " + ", ".join(f"{o.name}: {format_expr(o.value)}" for o in options) + " }" if options else "{}"


def _skill(s: ast.Skill) -> list[str]:
    lines = [f"skill {s.name} {{", f"{INDENT}path: {quote(s.path)}"]
    if s.encoder is not None:
        lines.append(f"{INDENT}encoder: {s.encoder}")
    if s.hyperparameters:
        lines.append(f"{INDENT}hyperparameters: {_options(s.hyperparameters)}")
    if s.params:
        lines.append(f"{INDENT}params: {_options(s.params)}")
    return [*lines, "}"]


def _policy(p: ast.Policy) -> list[str]:
    lines = [f"policy {p.name} {{",
             f"{INDENT}inputs: [{', '.join(format_expr(i) for i in p.inputs)}]",
             f"{INDENT}outputs: [{', '.join(p.outputs)}]"]
    if p.hyperparameters:
        lines.append(f"{INDENT}hyperparameters: {_options(p.hyperparameters)}")
    if p.data is not None:
        lines.append(f"{INDENT}data: {quote(p.data)}")
    return [*lines, "}"]


def _args(positional=(), named=()) -> str:
    parts = [format_expr(a) for a in positional] + [f"{o.name} = {format_expr(o.value)}" for o in named]
    return f"({', '.join(parts)})" if parts else ""


def _body(nodes, depth: int) -> list[str]:
    return [line for n in nodes if n is not None for line in _node(n, depth)]


def _block(head: str, nodes, depth: int) -> list[str]:
    pad = INDENT * depth
    inner = _body(nodes, depth + 1)
    return [f"{pad}{head} {{", *inner, f"{pad}}}"] if inner else [f"{pad}{head} {{}}"]


def _node(n: ast.TreeNode, depth: int) -> list[str]:
    lines = _plain_node(n, depth)
    if n.hooks:
        lines.insert(0, INDENT * depth + " ".join(map(format_hook, n.hooks)))
    return [*_notes().take(n, INDENT * depth), *lines]


def format_hook(hook: ast.Hook) -> str:
    """``@skip_if(bb.done)``, ``@on_success(bb.n = bb.n + 1)``: a pre-condition or post-action in .task text."""
    if hook.condition is not None:
        return f"@{hook.kind}({format_expr(hook.condition)})"
    return f"@{hook.kind}(" + ", ".join(f"bb.{o.name} = {format_expr(o.value)}" for o in hook.assignments) + ")"


def yaml_hooks(n: ast.TreeNode) -> dict:
    """The YAML entries of a node's pre-conditions and post-actions (``_skip_if: bb.done``)."""
    return {f"_{h.kind}": yaml_expr(h.condition) if h.condition is not None
            else {o.name: yaml_expr(o.value) for o in h.assignments} for h in n.hooks}


def _plain_node(n: ast.TreeNode, depth: int) -> list[str]:
    pad = INDENT * depth
    label = f" {quote(n.name)}" if isinstance(n, ast.Composite) and n.name is not None else ""
    if isinstance(n, ast.Sequence | ast.Fallback):
        kind = "sequence" if isinstance(n, ast.Sequence) else "fallback"
        return _block(f"{kind} {'memory' if n.memory else 'reactive'}{label}", n.children, depth)
    if isinstance(n, ast.Switch):
        variable = format_expr(n.variable) if n.variable is not None else ""
        cases = [line for value, child in zip(n.cases, n.children, strict=False)
                 for line in _block(f"case({format_expr(value)})", [child], depth + 1)]
        default = _block("default", [n.default], depth + 1) if n.default is not None else []
        return [f"{pad}switch({variable}) {{", *cases, *default, f"{pad}}}"]
    if isinstance(n, ast.Parallel):
        named = [ast.Option(k, v) for k, v in (("success", n.success), ("failure", n.failure)) if v is not None]
        return _block(f"parallel {n.policy}{_args((), named)}{label}", n.children, depth)
    if isinstance(n, ast.Retry | ast.Repeat):
        kind = DECORATOR_KEYWORDS[type(n)]
        times = [ast.Name("forever")] if n.forever else [n.times] if n.times is not None else []
        return _block(f"{kind}{_args(times)}", [n.child], depth)
    if isinstance(n, ast.Timeout | ast.Delay):
        seconds = [n.seconds] if n.seconds is not None else []
        return _block(f"{DECORATOR_KEYWORDS[type(n)]}{_args(seconds)}", [n.child], depth)
    if type(n) in DECORATOR_KEYWORDS:  # the decorators without an argument
        return _block(DECORATOR_KEYWORDS[type(n)], [n.child], depth)
    if isinstance(n, ast.Guard):
        if isinstance(n.condition, ast.Condition):
            return _block(f"guard({format_expr(n.condition.expr)})", [n.child], depth)
        return _block("guard", [n.condition, n.child], depth)
    if isinstance(n, ast.Learn):
        named = [ast.Option("relabel", ast.Name(n.relabel))] if n.relabel != "none" else []
        named += [ast.Option("point", n.point)] if n.point is not None else []
        return _block(f"learn {n.policy}{_args((), named)}", [n.child], depth)
    return [pad + _leaf(n)]


def _leaf(n: ast.TreeNode) -> str:
    if isinstance(n, ast.Condition):
        return f"condition {format_expr(n.expr)}"
    if isinstance(n, ast.SkillCall):
        named = [ast.Option(k, v) for k, v in (("goal", n.goal), ("start", n.start)) if v is not None]
        return f"skill {n.skill}{_args((), [*named, *n.params])}"
    if isinstance(n, ast.Gripper):
        return f"gripper {n.command}"
    if isinstance(n, ast.MoveHome):
        return "home" + _args((), [ast.Option("duration", n.duration)] if n.duration is not None else [])
    if isinstance(n, ast.Wait):
        return f"wait({format_expr(n.seconds)})"
    if isinstance(n, ast.Look):
        return "look" + _args(n.markers)
    if isinstance(n, ast.SetBlackboard):
        assignments = [ast.Option(n.key, n.value), *n.more]
        return "set " + ", ".join(f"bb.{o.name} = {format_expr(o.value)}" for o in assignments)
    if isinstance(n, ast.Predict):
        return f"predict {n.policy}"
    if isinstance(n, ast.ActionCall):
        return f"action {n.action}{_args((), n.args)}"
    if isinstance(n, ast.SubtreeCall):
        return f"subtree {n.subtree}{_args((), n.args)}"
    raise TypeError(f"not a tree node: {n!r}")


# -------------------------------------------------------------------------------------- YAML text
def to_yaml(task: ast.Task, comments: Comments | None = None) -> str:
    """The task as a YAML document, with ``comments`` as :func:`to_task` writes them."""
    with _writing(comments) as notes:
        doc = _yaml_document(task, notes)
    text = yaml.safe_dump(doc, sort_keys=False, allow_unicode=True, width=110, default_flow_style=False)
    return notes.restore(text) if notes.placed or notes.head or notes.above or notes.end else text


def _yaml_document(task: ast.Task, notes: Comments) -> dict:
    def declared(items, value) -> dict:  # name -> value, each with its comments' placeholder first
        return {k: v for item in items for k, v in (*notes.yaml_key(item).items(), (item.name, value(item)))}

    doc: dict = {}
    if task.name:
        doc["task"] = task.name
    doc.update(notes.yaml_key(*task.includes, *task.imports))  # a list of strings holds no comments
    if task.includes:
        doc["include"] = [i.path for i in task.includes]
    if task.imports:
        doc["import"] = [i.module for i in task.imports]
    if task.params:
        doc["params"] = declared(task.params, _yaml_param)
    if task.markers:
        doc["markers"] = declared(task.markers, lambda m: m.marker_id)
    if task.skills:
        doc["skills"] = declared(task.skills, _yaml_skill)
    if task.subtrees:
        doc["subtrees"] = declared(task.subtrees, lambda s: {
            "params": {p.name: _yaml_param(p) for p in s.params},
            **({"tree": yaml_node(s.body)} if s.body is not None else {})})
    if task.policies:
        doc["policies"] = declared(task.policies, _yaml_policy)
    if task.tree is not None:
        doc["tree"] = yaml_node(task.tree)
    return doc


def yaml_comments(n: ast.Node) -> dict:
    """The placeholder entry of ``n``'s comments for :func:`to_yaml` (none outside it)."""
    return _notes().yaml_key(n)


def yaml_expr(e: ast.Expr):
    """An expression as a YAML value: plain numbers and bools natively, lists as lists, else its text."""
    if isinstance(e, ast.Number) and e.unit is None:
        _number(e.value)
        return e.value
    if isinstance(e, ast.Bool):
        return e.value
    if isinstance(e, ast.ListExpr):
        return [yaml_expr(i) for i in e.items]
    return format_expr(e)


def _yaml_options(options) -> dict:
    return {o.name: yaml_expr(o.value) for o in options}


def _yaml_param(p: ast.Param) -> dict:
    return {"type": p.type, **({"default": yaml_expr(p.default)} if p.default is not None else {})}


def _yaml_skill(s: ast.Skill) -> dict:
    out = {"path": s.path}
    if s.encoder is not None:
        out["encoder"] = s.encoder
    if s.hyperparameters:
        out["hyperparameters"] = _yaml_options(s.hyperparameters)
    if s.params:
        out["params"] = _yaml_options(s.params)
    return out


def _yaml_policy(p: ast.Policy) -> dict:
    out = {"inputs": [yaml_expr(i) for i in p.inputs], "outputs": list(p.outputs)}
    if p.hyperparameters:
        out["hyperparameters"] = _yaml_options(p.hyperparameters)
    if p.data is not None:
        out["data"] = p.data
    return out


def yaml_node(n: ast.TreeNode) -> dict:
    """A tree node as the YAML mapping the YAML front end reads."""
    from skilldsl.lang.format_yaml import yaml_node as build

    return build(n)
