"""Tree nodes -> the YAML mappings read by :mod:`skilldsl.lang.yaml_front` (used by :mod:`.format`)."""

from __future__ import annotations

from skilldsl.lang import ast
from skilldsl.lang.comments import yaml_comments
from skilldsl.lang.format_expr import format_expr, yaml_expr, yaml_hooks
from skilldsl.lang.kinds import kind_of_node


def yaml_node(n: ast.TreeNode) -> dict:
    """A tree node as a YAML mapping: its kind key first (holding the main argument), then options, then its
    pre-conditions and post-actions."""
    return {**yaml_comments(n), **_plain_node(n), **yaml_hooks(n)}


def _plain_node(n: ast.TreeNode) -> dict:
    def with_child(out: dict, child) -> dict:
        if child is not None:
            out["child"] = yaml_node(child)
        return out

    def options(items) -> dict:
        return {o.name: yaml_expr(o.value) for o in items}

    if isinstance(n, ast.Switch):
        out = {"switch": yaml_expr(n.variable) if n.variable is not None else None,
               "cases": [{"case": yaml_expr(v), "child": yaml_node(c)} for v, c in zip(n.cases, n.children,
                                                                                       strict=False)]}
        return {**out, **({"default": yaml_node(n.default)} if n.default is not None else {})}
    if isinstance(n, ast.Sequence | ast.Fallback | ast.Parallel):
        kind = {ast.Sequence: "sequence", ast.Fallback: "fallback", ast.Parallel: "parallel"}[type(n)]
        out = {kind: n.policy if isinstance(n, ast.Parallel) else ("memory" if n.memory else "reactive")}
        if isinstance(n, ast.Parallel):
            out.update({k: yaml_expr(v) for k, v in (("success", n.success), ("failure", n.failure))
                        if v is not None})
        if n.name is not None:
            out["name"] = n.name
        out["children"] = [yaml_node(c) for c in n.children]
        return out
    kind = kind_of_node(n)
    if kind is not None and kind.generic:  # decorator-shaped: {keyword: argument, child: NODE}
        return _declared(n, kind, with_child)
    if isinstance(n, ast.Guard):
        if isinstance(n.condition, ast.Condition) and not n.condition.hooks:
            condition = format_expr(n.condition.expr)
        else:
            condition = yaml_node(n.condition) if n.condition is not None else None
        return with_child({"guard": condition}, n.child)
    if isinstance(n, ast.Learn):
        out = {"learn": n.policy}
        if n.relabel != "none":
            out["relabel"] = n.relabel
        if n.point is not None:
            out["point"] = yaml_expr(n.point)
        return with_child(out, n.child)
    if isinstance(n, ast.Condition):
        return {"condition": yaml_expr(n.expr)}
    if isinstance(n, ast.SkillCall):
        out = {"skill": n.skill}
        out.update({k: yaml_expr(v) for k, v in (("goal", n.goal), ("start", n.start)) if v is not None})
        return {**out, **options(n.params)}
    if isinstance(n, ast.Gripper):
        return {"gripper": n.command}
    if isinstance(n, ast.MoveHome):
        return {"home": None, **({"duration": yaml_expr(n.duration)} if n.duration is not None else {})}
    if isinstance(n, ast.Wait):
        return {"wait": yaml_expr(n.seconds)}
    if isinstance(n, ast.Look):
        return {"look": [yaml_expr(m) for m in n.markers] if n.markers else None}
    if isinstance(n, ast.SetBlackboard):
        if n.more:
            return {"set": options([ast.Option(n.key, n.value), *n.more])}
        return {"set": n.key, "value": yaml_expr(n.value)}
    if isinstance(n, ast.Predict):
        return {"predict": n.policy}
    if isinstance(n, ast.ActionCall):
        return {"action": n.action, **options(n.args)}
    if isinstance(n, ast.SubtreeCall):
        return {"subtree": n.subtree, **options(n.args)}
    raise TypeError(f"not a tree node: {n!r}")


def _declared(n: ast.TreeNode, kind, with_child) -> dict:
    if kind.argument is None:  # the child is the kind key's value
        child = n.child if kind.children == "one" else None
        return {kind.keyword: yaml_node(child) if child is not None else None}
    value = getattr(n, kind.argument.field)
    if kind.argument.forever and n.forever:
        value = "forever"
    elif value is not None:
        value = yaml_expr(value)
    return with_child({kind.keyword: value}, n.child) if kind.children == "one" else {kind.keyword: value}
