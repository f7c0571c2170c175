"""The node-kind table (skilldsl.lang.kinds): every kind declared once, and a plugin's kind added through the
same declaration works in every stage - both syntaxes, checking, printing, the editor, compiling, running."""

from __future__ import annotations

import inspect
from dataclasses import dataclass

import py_trees
import pytest
from lang_helpers import parse

from skilldsl import api
from skilldsl.lang import ast, kinds, parser_tables
from skilldsl.lang.format import to_task, to_yaml
from skilldsl.robot.kinematic import KinematicRobot


def test_every_tree_node_class_of_the_ast_is_one_kind():
    abstract = {ast.TreeNode, ast.Composite, ast.Decorator, ast.Leaf}
    classes = {c for _, c in inspect.getmembers(ast, inspect.isclass)
               if issubclass(c, ast.TreeNode) and c not in abstract}
    declared = kinds.node_kinds()
    assert classes == {k.node for k in declared.values()}
    assert all(kinds.kind_of(k.node.__new__(k.node)) == keyword for keyword, k in declared.items())


def test_the_grammar_reads_the_core_decorators_of_the_table():
    text = parser_tables.grammar_text()
    assert parser_tables.with_kinds(text) == text, "regenerate with `python -m skilldsl.lang.parser_tables`"
    assert "|cooldown" in parser_tables.kind_terminal()


def test_the_long_running_kinds_are_the_robot_time_leaves():
    long = {k for k, kind in kinds.node_kinds().items() if kind.long_running}
    assert long == {"skill", "gripper", "home", "wait", "look_from"}


@dataclass(frozen=True)
class Labelled(ast.Decorator):
    """Runs the child under the name ``label`` (a plugin's decorator, for this test)."""

    label: ast.Expr | None = None


def _compile_labelled(compiler, node: Labelled):
    return py_trees.decorators.PassThrough(str(compiler.static(node.label, "the label")), compiler.node(node.child))


def _check_labelled(validator, node: Labelled, checker):
    checker.check(node.label, "string", "the label")


@pytest.fixture
def labelled():
    kinds.add_node_kind(kinds.NodeKind("labelled", Labelled, kinds.Argument("label", what="the label"),
                                       compile=_compile_labelled, check=_check_labelled))
    try:
        yield
    finally:
        kinds.remove_node_kind("labelled")


TASK = 'task t\n\ntree {\n    labelled("outer") {\n        wait(0.1 s)\n    }\n}\n'


def test_a_plugin_kind_works_in_both_syntaxes_and_runs(labelled, tmp_path):
    task = parse(TASK)
    assert task.tree == Labelled(child=ast.Wait(ast.Number(0.1, "s")), label=ast.String("outer"))
    assert parse(to_yaml(task), "yaml") == task and to_task(task) == TASK
    assert to_yaml(task).startswith("task: t\ntree:\n  labelled: '\"outer\"'\n  child:\n")
    path = tmp_path / "t.task"
    path.write_text(TASK)
    compiled = api.compile(api.load_task(path))
    assert isinstance(compiled.root, py_trees.decorators.PassThrough) and compiled.root.name == "outer"
    assert api.run_task(compiled, robot=KinematicRobot()).status == "SUCCESS"


def test_a_plugin_kind_after_an_expression_and_under_a_hook(labelled):
    task = parse("task t\ntree { sequence memory {\n  condition 1 > 0\n  @skip_if(false) labelled('a') { wait(1 s) }\n"
                 "  set bb.a = 1\n  labelled(bb.a) { look }\n} }\n")
    assert [type(c) for c in task.tree.children] == [ast.Condition, Labelled, ast.SetBlackboard, Labelled]
    assert task.tree.children[1].hooks[0].kind == "skip_if"


def test_a_plugin_kind_is_checked_and_documented(labelled, check, tmp_path):
    (diagnostic,) = check("task t\ntree {\n    labelled { wait(1 s) }\n}\n")
    assert (diagnostic.span.line, diagnostic.span.column, diagnostic.message) == (3, 5, "labelled needs an argument")
    (diagnostic,) = check("task t\ntree {\n    labelled(3 s) { wait(1 s) }\n}\n")
    assert (diagnostic.span.line, diagnostic.span.column) == (3, 14)
    assert diagnostic.message == "the label must be a string, not a number"
    (diagnostic,) = check("task t\ntree {\n    labelled(bb.x + ) { wait(1 s) }\n}\n")
    assert diagnostic.message.startswith("syntax error: unexpected ')'") and diagnostic.span.line == 3

    from skilldsl.lang.schema import task_schema
    from skilldsl.lsp.symbols import lookup

    assert lookup("labelled", None).doc.startswith("Runs the child under the name")
    assert "labelled" in task_schema()["$defs"]


def test_after_removal_the_keyword_is_unknown_again(check):
    diagnostic = check(TASK)[0]
    assert diagnostic.message.startswith("syntax error: unexpected 'labelled'")


@pytest.mark.parametrize("kind, message", [
    (kinds.NodeKind("delay", Labelled, compile=_compile_labelled), "already exists"),
    (kinds.NodeKind("_x", Labelled, compile=_compile_labelled), "not a plain name"),
    (kinds.NodeKind("labelled", Labelled), "compile function"),
    (kinds.NodeKind("labelled", Labelled, children="many", compile=_compile_labelled), "decorator-shaped"),
    (kinds.NodeKind("labelled", ast.Delay, compile=_compile_labelled), "already belongs to node kind 'delay'"),
])
def test_a_kind_that_cannot_work_is_refused(kind, message):
    with pytest.raises(ValueError, match=message):
        kinds.add_node_kind(kind)


@dataclass(frozen=True)
class Beep(ast.Leaf):
    """Beeps ``times`` times (a plugin's leaf, for this test)."""

    times: ast.Expr | None = None


def test_a_plugin_leaf_kind(check, tmp_path):
    kind = kinds.NodeKind("beep", Beep, kinds.Argument("times", "count"), children="none", options=(),
                          compile=lambda compiler, node: py_trees.behaviours.Success(f"beep {node.times.value}"))
    kinds.add_node_kind(kind)
    try:
        text = "task t\n\ntree {\n    sequence memory {\n        beep(2)\n        wait(0.1 s)\n    }\n}\n"
        task = parse(text)
        assert task.tree.children[0] == Beep(times=ast.Number(2))
        assert to_task(task) == text and parse(to_yaml(task), "yaml") == task and "- beep: 2" in to_yaml(task)
        (diagnostic,) = check("task t\ntree {\n    beep(1) { wait(1 s) }\n}\n")
        located = (diagnostic.span.line, diagnostic.span.column, diagnostic.message)
        assert located == (3, 13, "unknown option 'child' of beep")
        (diagnostic,) = check("task t\ntree {\n    beep(0.5)\n}\n")
        assert diagnostic.message == "the count of beep must be a whole number of at least 1, not 0.5"
        path = tmp_path / "t.task"
        path.write_text(text)
        assert api.run_task(api.compile(api.load_task(path)), robot=KinematicRobot()).status == "SUCCESS"
    finally:
        kinds.remove_node_kind("beep")
