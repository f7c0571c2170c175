"""AST nodes keep the semantics of ``@dataclass(frozen=True)`` although their methods are shared."""

from __future__ import annotations

import copy
import dataclasses
import pickle

import pytest

from skilldsl.lang import ast

SPAN = ast.Span("a.task", 3, 7)


def test_equality_and_hash_ignore_spans_and_compare_fields():
    assert ast.Number(3, span=SPAN) == ast.Number(3)
    assert hash(ast.Number(3, span=SPAN)) == hash(ast.Number(3)) == hash((3, None))
    assert ast.Number(3) != ast.Number(3, "cm")
    assert ast.Name("x") != ast.Blackboard("x")  # same fields, other class
    task = ast.Task("t", path="a.task")
    assert task == ast.Task("t", path="b.task")  # path is compare=False
    assert {ast.Wait(ast.Number(1)), ast.Wait(ast.Number(1), span=SPAN)} == {ast.Wait(ast.Number(1))}


def test_repr_shows_the_repr_fields_in_order():
    assert repr(ast.Number(3, span=SPAN)) == "Number(value=3, unit=None)"
    assert repr(ast.Skill("pick", "skills/pick", encoder_span=SPAN)) == \
        "Skill(name='pick', path='skills/pick', encoder=None, hyperparameters=(), params=())"
    assert "path=" not in repr(ast.Task("t", path="a.task"))


def test_arguments_bind_as_a_dataclass_init():
    call = ast.Method(ast.Name("m"), "offset", (ast.Number(1),), span=SPAN)
    assert (call.receiver, call.method, call.args, call.span) == (ast.Name("m"), "offset", (ast.Number(1),), SPAN)
    assert ast.Sequence((ast.Wait(ast.Number(1)),), "s", False).memory is False
    assert ast.Invert().hooks == () and ast.Invert().child is None
    with pytest.raises(TypeError, match="positional"):
        ast.Name("x", SPAN)  # span is keyword-only
    with pytest.raises(TypeError, match="multiple values"):
        ast.Name("x", name="y")
    with pytest.raises(TypeError, match="unexpected keyword argument 'nam'"):
        ast.Name(nam="x")
    with pytest.raises(TypeError, match="missing required arguments: 'op', 'operand'"):
        ast.Unary()


def test_nodes_are_immutable():
    node = ast.Number(3)
    with pytest.raises(dataclasses.FrozenInstanceError):
        node.value = 4
    with pytest.raises(dataclasses.FrozenInstanceError):
        del node.value
    with pytest.raises(dataclasses.FrozenInstanceError):
        node.extra = 1


def test_dataclass_tools_copies_and_pickles_work():
    skill = ast.Skill("pick", "skills/pick", "gmr", span=SPAN, encoder_span=SPAN)
    moved = dataclasses.replace(skill, path="elsewhere")
    assert (moved.path, moved.encoder, moved.span, moved.encoder_span) == ("elsewhere", "gmr", SPAN, SPAN)
    assert [f.name for f in dataclasses.fields(ast.SkillCall)] == ["span", "hooks", "skill", "goal", "start",
                                                                   "params"]
    assert ast.SkillCall.__match_args__ == ("skill", "goal", "start", "params")
    tree = ast.Sequence((ast.Wait(ast.Number(1, "s", span=SPAN)),), hooks=(ast.Hook("post"),))
    for clone in (pickle.loads(pickle.dumps(tree)), copy.deepcopy(tree), copy.copy(tree)):
        assert clone == tree and clone.children[0].seconds.span == SPAN


def test_children_include_keyword_only_hooks_first():
    hook = ast.Hook("skip_if", ast.Bool(True))
    node = ast.Retry(ast.Wait(ast.Number(1)), ast.Number(2), hooks=(hook,))
    assert list(node.children_nodes()) == [hook, ast.Wait(ast.Number(1)), ast.Number(2)]
    assert [type(n).__name__ for n in node.walk()] == ["Retry", "Hook", "Bool", "Wait", "Number", "Number"]


def test_a_plugin_may_declare_a_node_as_a_frozen_dataclass():
    @dataclasses.dataclass(frozen=True)
    class Twice(ast.Decorator):
        times: int = 2

    node = Twice(ast.Wait(ast.Number(1)), times=3, span=SPAN)
    assert node == Twice(ast.Wait(ast.Number(1)), times=3) and node.child == ast.Wait(ast.Number(1))
    with pytest.raises(dataclasses.FrozenInstanceError):
        node.times = 4
