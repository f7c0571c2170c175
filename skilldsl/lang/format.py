"""AST -> source text, in either syntax: ``to_task(task)`` and ``to_yaml(task)``.

Parsing the output gives back an equal AST (spans aside): ``parse(to_task(t)) == t``. Expressions are
printed with the fewest parentheses that keep their structure (:func:`format_expr`).
"""

from __future__ import annotations

import yaml

from skilldsl.lang import ast
from skilldsl.lang.comments import Comments, being_written, writing
from skilldsl.lang.format_expr import format_expr, format_hook, yaml_expr, yaml_hooks
from skilldsl.lang.format_yaml import yaml_node
from skilldsl.lang.kinds import kind_of_node
from skilldsl.lang.syntax import quote

__all__ = ["format_expr", "format_hook", "format_param", "to_task", "to_yaml", "yaml_expr", "yaml_hooks",
           "yaml_node"]

INDENT = "    "


# -------------------------------------------------------------------------------------- .task text
def to_task(task: ast.Task, comments: Comments | None = None) -> str:
    """The task in the grammar syntax (``.task``), with ``comments`` (:func:`skilldsl.lang.comments.attach`)
    above the declarations and nodes they were written above."""
    with writing(comments) as notes:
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
        blocks.append([line for p in task.params for line in (*notes.take(p), f"param {format_param(p)}")])
    if task.markers:
        blocks.append([line for m in task.markers
                       for line in (*notes.take(m), f"marker {m.name} = {m.marker_id}")])
    if task.blackboard:
        entries = [line for e in task.blackboard for line in (*notes.take(e, INDENT), INDENT + format_param(e))]
        blocks.append(["blackboard {", *entries, "}"])
    blocks += [[*notes.take(s), *_skill(s)] for s in task.skills]
    blocks += [[*notes.take(p), *_policy(p)] for p in task.policies]
    for subtree in task.subtrees:
        params = ", ".join(format_param(p) for p in subtree.params)
        scope = f" {subtree.scope}" if subtree.scope is not None else ""
        blocks.append([*notes.take(subtree), f"subtree {subtree.name}({params}){scope} {{",
                       *_body([subtree.body], 1), "}"])
    if task.tree is not None:
        blocks.append(["tree {", *_node(task.tree, 1), "}"])
    return blocks


def format_param(p: ast.Param) -> str:
    """A declaration as written in a .task file: ``[in|out|inout] name: type [= default]``."""
    default = f" = {format_expr(p.default)}" if p.default is not None else ""
    return (f"{p.port} " if p.port else "") + f"{p.name}: {p.type}{default}"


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
    if p.predict_with != "learnt":
        lines.append(f"{INDENT}predict_with: {p.predict_with}")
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
    return [*being_written().take(n, INDENT * depth), *lines]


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
    kind = kind_of_node(n)
    if kind is not None and kind.generic:  # decorator-shaped: keyword(argument) { child }
        head = kind.keyword + _args(_argument(n, kind))
        return _block(head, [n.child], depth) if kind.children == "one" else [pad + head]
    if isinstance(n, ast.Guard):
        if isinstance(n.condition, ast.Condition) and not n.condition.hooks:   # else the long form keeps them
            return _block(f"guard({format_expr(n.condition.expr)})", [n.child], depth)
        return _block("guard", [n.condition, n.child], depth)
    if isinstance(n, ast.Learn):
        named = [ast.Option("relabel", ast.Name(n.relabel))] if n.relabel != "none" else []
        named += [ast.Option("point", n.point)] if n.point is not None else []
        return _block(f"learn {n.policy}{_args((), named)}", [n.child], depth)
    return [pad + _leaf(n)]


def _argument(n: ast.TreeNode, kind) -> list[ast.Expr]:
    """The argument of a decorator-shaped node as written (``forever`` for a count without a limit)."""
    if kind.argument is None:
        return []
    if kind.argument.forever and n.forever:
        return [ast.Name("forever")]
    value = getattr(n, kind.argument.field)
    return [value] if value is not None else []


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
    with writing(comments) as notes:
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
    if task.blackboard:
        doc["blackboard"] = declared(task.blackboard, _yaml_param)
    if task.skills:
        doc["skills"] = declared(task.skills, _yaml_skill)
    if task.subtrees:
        doc["subtrees"] = declared(task.subtrees, lambda s: {
            "params": {p.name: _yaml_param(p) for p in s.params},
            **({"scope": s.scope} if s.scope is not None else {}),
            **({"tree": yaml_node(s.body)} if s.body is not None else {})})
    if task.policies:
        doc["policies"] = declared(task.policies, _yaml_policy)
    if task.tree is not None:
        doc["tree"] = yaml_node(task.tree)
    return doc


def _yaml_options(options) -> dict:
    return {o.name: yaml_expr(o.value) for o in options}


def _yaml_param(p: ast.Param) -> dict:
    return {"type": p.type, **({"default": yaml_expr(p.default)} if p.default is not None else {}),
            **({"port": p.port} if p.port is not None else {})}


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
    if p.predict_with != "learnt":
        out["predict_with"] = p.predict_with
    return out
