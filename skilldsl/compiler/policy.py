"""Compiling the BLS nodes: ``predict POLICY`` and ``learn POLICY(point) { child }``.

A ``predict`` inside ``learn`` blocks of the same policy records its prediction with each of them, so that a
success of the child can relabel and learn from it (:mod:`skilldsl.nodes.bls`).
"""

from __future__ import annotations

import py_trees

from skilldsl.nodes.bls import BLSLearnOnSuccess, BLSPredict, PolicySpec


def _spec(compiler, name: str, span) -> PolicySpec | None:
    declaration = compiler.task.policy(name)
    if declaration is None:
        compiler.reporter.unknown("policy", name, span, [p.name for p in compiler.task.policies])
        return None
    hyperparameters = tuple((o.name, compiler.static(o.value, f"hyperparameter '{o.name}'"))
                            for o in declaration.hyperparameters)
    data = None if declaration.data is None else (compiler.base / declaration.data).resolve()
    return PolicySpec(name, tuple(declaration.outputs), hyperparameters, data, declaration.predict_with)


def _learn_stack(compiler) -> list[BLSLearnOnSuccess]:
    return compiler.__dict__.setdefault("_bls_learn_stack", [])


def compile_predict(compiler, node) -> py_trees.behaviour.Behaviour:
    """A :class:`BLSPredict` linked to the enclosing ``learn`` nodes."""
    spec = _spec(compiler, node.policy, node.span)
    if spec is None:
        return py_trees.behaviours.Failure(node.policy)
    declaration = compiler.task.policy(node.policy)
    inputs = [compiler.value(expr) for expr in declaration.inputs]
    behaviour = BLSPredict(f"predict {node.policy}", spec, inputs,
                           source=str(node.span) if node.span is not None else None)
    behaviour.recorders = [learn for learn in _learn_stack(compiler) if learn.spec.name == spec.name]
    behaviour.keys = tuple(compiler.entry_key(name, node.span) for name in spec.outputs)
    return behaviour


def compile_learn(compiler, node) -> py_trees.behaviour.Behaviour:
    """A :class:`BLSLearnOnSuccess` around the compiled child."""
    spec = _spec(compiler, node.policy, node.span)
    if spec is None:
        return compiler.node(node.child)
    point = compiler.value(node.point)
    try:
        learn = BLSLearnOnSuccess(f"learn {node.policy}", py_trees.behaviours.Success("placeholder"), spec,
                                  node.relabel, point)
    except ValueError as error:
        compiler.reporter.error(str(error), node.span)
        return compiler.node(node.child)
    learn.keys = tuple(compiler.entry_key(name, node.span) for name in spec.outputs)
    stack = _learn_stack(compiler)
    stack.append(learn)
    try:
        child = compiler.node(node.child)
    finally:
        stack.pop()
    learn.children = [child]
    learn.decorated = child
    child.parent = learn
    return learn
