"""Hypothesis strategies for random task ASTs (in the parser's normal form)."""

from __future__ import annotations

from dataclasses import replace

from hypothesis import strategies as st

from skilldsl.lang import ast as A
from skilldsl.lang.kinds import node_kinds

KEYWORDS = {
    "bb", "true", "false", "and", "or", "not", "task", "include", "param", "marker", "skill", "policy", "subtree",
    "tree", "sequence", "fallback", "parallel", "retry", "repeat", "timeout", "invert", "force_success",
    "force_failure", "guard", "learn", "condition", "gripper", "home", "wait", "look", "set", "predict", "action",
    "goal", "start", "name", "children", "child", "delay", "run_once", "keep_running_until_failure", "forever",
    "if", "else", "switch", "case", "default", *node_kinds(),
}

names = st.from_regex(r"[a-z_][a-z0-9_]{0,7}", fullmatch=True).filter(lambda s: s not in KEYWORDS)
texts = st.text(st.characters(min_codepoint=32, max_codepoint=0x24F, exclude_categories=("Cc", "Cs")), max_size=12)
numbers = st.one_of(st.integers(-10**6, 10**6), st.floats(allow_nan=False, allow_infinity=False, width=64))
units = st.sampled_from([None, None, *A.UNITS])

leaf_exprs = st.one_of(
    st.builds(A.Number, numbers, units),
    st.builds(A.String, texts),
    st.builds(A.Bool, st.booleans()),
    st.builds(A.Name, names),
    st.builds(A.Blackboard, names),
)


def _compound(children):
    args = st.lists(children, max_size=3).map(tuple)
    return st.one_of(
        st.builds(A.Vector, st.tuples(children, children, children)),
        st.builds(A.ListExpr, args),
        st.builds(A.Call, names, args),
        st.builds(A.Method, children, names, args),
        st.builds(A.Attribute, children, names),
        st.builds(A.Unary, st.sampled_from(["-", "not"]), children),
        st.builds(A.Binary, st.sampled_from([op for group in A.BINARY_PRECEDENCE for op in group]), children,
                  children),
        st.builds(A.Conditional, children, children, children),
    )


exprs = st.recursive(leaf_exprs, _compound, max_leaves=12)


#: names of call arguments: a leading underscore marks a pre-condition or post-action instead
argument_names = names.filter(lambda s: not s.startswith("_"))


def options(max_size=3, keys=argument_names):
    return st.lists(st.tuples(keys, exprs), max_size=max_size, unique_by=lambda p: p[0]).map(
        lambda pairs: tuple(A.Option(n, v) for n, v in pairs))


def _hook(kind):
    if kind in A.PRE_CONDITIONS:
        return st.builds(A.Hook, st.just(kind), exprs)
    if kind in A.ANNOTATIONS:
        return st.builds(A.Hook, st.just(kind), when=st.sampled_from(A.BREAK_WHEN))
    return st.builds(A.Hook, st.just(kind), assignments=options(keys=names).filter(bool))


hooks = st.lists(st.sampled_from(A.HOOK_KINDS), max_size=3, unique=True).flatmap(
    lambda kinds: st.tuples(*(_hook(k) for k in sorted(kinds, key=A.HOOK_KINDS.index))))


def _with_hooks(nodes):
    """Nodes of ``nodes``, a third of them with pre-conditions and post-actions."""
    return st.one_of(nodes, nodes, st.builds(lambda n, h: replace(n, hooks=h), nodes, hooks))


leaf_nodes = _with_hooks(st.one_of(
    st.builds(A.Condition, exprs),
    st.builds(A.SkillCall, names, st.none() | exprs, st.none() | exprs, options()),
    st.builds(A.Gripper, st.sampled_from(A.GRIPPER_COMMANDS)),
    st.builds(A.MoveHome, st.none() | exprs),
    st.builds(A.Wait, exprs),
    st.builds(A.Look, st.lists(exprs, max_size=3).map(tuple)),
    st.builds(A.SetBlackboard, names, exprs),
    options().filter(lambda o: len(o) >= 2).map(lambda o: A.SetBlackboard(o[0].name, o[0].value, o[1:])),
    st.builds(A.Predict, names),
    st.builds(A.ActionCall, names, options()),
    st.builds(A.SubtreeCall, names, options()),
))


def _tree(children):
    kids = st.lists(children, max_size=3).map(tuple)
    label = st.none() | texts
    maybe_child = st.none() | children
    return st.one_of(
        st.builds(A.Sequence, children=kids, name=label, memory=st.booleans()),
        st.builds(A.Fallback, children=kids, name=label, memory=st.booleans()),
        st.builds(A.Parallel, children=kids, name=label, policy=st.sampled_from(A.PARALLEL_POLICIES),
                  success=st.none() | exprs, failure=st.none() | exprs),
        st.lists(st.tuples(exprs, children), min_size=1, max_size=3).flatmap(
            lambda cases: st.builds(A.Switch, variable=exprs, cases=st.just(tuple(v for v, _ in cases)),
                                    children=(st.none() | children).map(
                                        lambda d, c=cases: tuple(n for _, n in c) + ((d,) if d else ())))),
        *_decorators(maybe_child),
        st.builds(A.Guard, child=maybe_child, condition=st.builds(A.Condition, exprs)),
        st.builds(A.Guard, child=children, condition=children),
        st.builds(A.Learn, child=maybe_child, policy=names, relabel=st.sampled_from(A.RELABEL_MODES),
                  point=st.none() | exprs),
    )


def _decorators(maybe_child) -> list:
    """Every decorator-shaped kind of the node-kind table (and leaf-shaped: no child), with its argument (and
    ``forever`` where it may)."""
    out = []
    for kind in node_kinds().values():
        if not kind.generic:
            continue
        argument = kind.argument
        child = {"child": maybe_child} if kind.children == "one" else {}  # leaf-shaped: look_from(pose)
        out.append(st.builds(kind.node, **child, **({argument.field: exprs} if argument else {})))
        if argument is not None and argument.forever:
            out.append(st.builds(kind.node, **child, forever=st.just(True)))
    return out


tree_nodes = st.recursive(leaf_nodes, lambda children: _with_hooks(_tree(children)), max_leaves=10)


def _unique(items, key=lambda x: x.name):
    seen, out = set(), []
    for item in items:
        if key(item) not in seen:
            seen.add(key(item))
            out.append(item)
    return tuple(out)


params = st.lists(st.builds(A.Param, names, st.sampled_from(A.PARAM_TYPES), st.none() | exprs), max_size=3)
tasks = st.builds(
    A.Task,
    name=names,
    params=params.map(_unique),
    markers=st.lists(st.builds(A.Marker, names, st.integers(0, 1000)), max_size=3).map(_unique),
    skills=st.lists(st.builds(A.Skill, names, texts, st.none() | names, options(), options()), max_size=2)
    .map(_unique),
    subtrees=st.lists(st.builds(A.Subtree, names, params.map(_unique), tree_nodes), max_size=2).map(_unique),
    policies=st.lists(st.builds(A.Policy, names, st.lists(exprs, max_size=2).map(tuple),
                                st.lists(names, max_size=2, unique=True).map(tuple), options(),
                                st.none() | texts), max_size=2).map(_unique),
    includes=st.lists(st.builds(A.Include, texts), max_size=2).map(tuple),
    tree=st.none() | tree_nodes,
    imports=st.lists(st.builds(A.Import, st.lists(names, min_size=1, max_size=3).map(".".join)), max_size=2)
    .map(tuple),
)
