"""``@break`` / ``@break(after)`` (YAML ``_break: before|after``): a breakpoint written into the task file, in both
syntaxes, printed back, in the schema, marked on the compiled node and changing nothing else about it."""

from __future__ import annotations

import pytest
from lang_helpers import parse

from skilldsl import api
from skilldsl.lang import ast
from skilldsl.lang.format import to_task, to_yaml

TASK = """task t

tree {
    sequence memory "main" {
        @break
        wait(0.1 s)
        @skip_if(false) @break(after)
        set bb.n = 1
    }
}
"""

YAML = """task: t
tree:
  sequence: memory
  name: main
  children:
  - {wait: 0.1 s, _break: before}
  - {set: n, value: 1, _skip_if: false, _break: after}
"""


def test_both_syntaxes_give_the_same_ast_and_print_back():
    task = parse(TASK)
    assert parse(YAML, "yaml") == task
    assert parse(to_yaml(task), "yaml") == task and to_task(task) == TASK
    wait, assign = task.tree.children
    assert [(h.kind, h.when) for h in wait.hooks] == [("break", "before")]
    assert [h.kind for h in assign.hooks] == ["skip_if", "break"] and assign.hooks[1].when == "after"


def test_an_empty_yaml_break_is_before():
    task = parse("task: t\ntree: {wait: 1, _break: }\n", "yaml")
    assert task.tree.hooks == (ast.Hook("break", when="before"),)


def test_the_compiled_nodes_carry_the_mark_and_no_wrapper(tmp_path):
    path = tmp_path / "t.task"
    path.write_text(TASK)
    root = api.compile(api.load_task(path)).root
    wait, hooked = root.children
    assert type(wait).__name__ == "Wait" and wait.breakpoint == "before"
    assert type(hooked).__name__ == "Hooked" and hooked.name == "skip_if false" and hooked.breakpoint == "after"
    assert not hasattr(hooked.decorated, "breakpoint")


@pytest.mark.parametrize("text", ["@break(later) wait(1 s)", "@break(bb.x) wait(1 s)"])
def test_errors(check, text):
    messages = [d.message for d in check(f"task t\ntree {{\n    {text}\n}}\n")]
    assert "break takes before or after" in messages, messages


def test_yaml_errors(check):
    messages = [d.message for d in check("task: t\ntree: {wait: 1, _break: {a: 1}}\n", syntax="yaml")]
    assert "break takes before or after" in messages, messages


def test_the_schema_knows_it():
    jsonschema = pytest.importorskip("jsonschema")
    import yaml

    from skilldsl.lang.schema import task_schema

    jsonschema.validate(yaml.safe_load(YAML), task_schema())
    jsonschema.validate({"task": "t", "tree": {"skill": "s", "goal": "tcp()", "_break": "after"}}, task_schema())
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate({"task": "t", "tree": {"wait": 1, "_break": "later"}}, task_schema())
