"""cooldown(t) { child }: the decorator added through the node-kind table alone (skilldsl.lang.kinds) - parsed
the same from both syntaxes, printed back, checked with located errors, in the schema and the editor, compiled,
and ticked on the kinematic robot's clock."""

from __future__ import annotations

import json

import pytest
import yaml
from lang_helpers import parse

from skilldsl import api
from skilldsl.lang import ast
from skilldsl.lang.format import to_task, to_yaml
from skilldsl.lang.schema import task_schema
from skilldsl.nodes.decorators import RobotClockCooldown
from skilldsl.robot.kinematic import KinematicRobot

TASK = """task t

tree {
    sequence memory {
        set bb.n = 0
        force_success {
            timeout(2.05 s) {
                keep_running_until_failure {
                    fallback memory {
                        cooldown(0.5 s) {
                            set bb.n = bb.n + 1
                        }
                        condition true
                    }
                }
            }
        }
        condition bb.n == 5
    }
}
"""

YAML = """task: t
tree:
  cooldown: 500 ms
  child:
    wait: 1 s
"""


def run(tmp_path, text: str):
    path = tmp_path / "t.task"
    path.write_text(text)
    trace = tmp_path / "trace.jsonl"
    result = api.run_task(api.compile(api.load_task(path)), robot=KinematicRobot(), trace=trace)
    events = [json.loads(line) for line in trace.read_text().splitlines()]
    return result, [(e["t"], e["key"], e["value"]) for e in events if e["event"] == "blackboard"]


def test_both_syntaxes_give_the_same_ast_and_print_back():
    task = parse(TASK)
    cooldown = task.tree.children[1].child.child.child.children[0]
    assert isinstance(cooldown, ast.Cooldown) and cooldown.seconds == ast.Number(0.5, "s")
    assert parse(to_yaml(task), "yaml") == task and to_task(task) == TASK
    assert "cooldown: 0.5 s" in to_yaml(task)
    from_yaml = parse(YAML, "yaml")
    assert from_yaml == parse("task t\ntree { cooldown(500 ms) { wait(1 s) } }\n")
    assert to_yaml(from_yaml) == YAML and parse(to_task(from_yaml)) == from_yaml


def test_it_answers_failure_for_its_duration_of_robot_time_after_the_child_ended(tmp_path):
    result, writes = run(tmp_path, TASK)
    assert result.status == "SUCCESS"
    fired = [t for t, key, value in writes if key == "/n" and value > 0]
    assert fired == pytest.approx([0.0, 0.5, 1.0, 1.5, 2.0], abs=1e-6)  # every 0.5 s of robot time, not sooner


def test_a_halted_child_starts_no_cooldown_and_an_ended_one_does(tmp_path):
    text = ("task t\ntree { sequence memory {\n  set bb.k = 0\n  set bb.j = 0\n"
            "  repeat(2) { force_success { timeout(0.2 s) { cooldown(5 s) { sequence memory {\n"
            "    set bb.k = bb.k + 1\n    wait(1 s)\n  } } } } }\n"
            "  repeat(2) { force_success { cooldown(5 s) { set bb.j = bb.j + 1 } } }\n"
            "  condition bb.k == 2 and bb.j == 1\n} }\n")
    result, writes = run(tmp_path, text)
    assert result.status == "SUCCESS", result.reason
    (second,) = [t for t, key, value in writes if key == "/k" and value == 2]
    assert second == pytest.approx(0.2, abs=0.021)  # at once after the timeout halted the first run


def test_it_compiles_to_the_robot_clock_cooldown():
    task = parse("task t\ntree { cooldown(1.5 s) { wait(1 s) } }\n")
    root = api.compile(task).root
    assert isinstance(root, RobotClockCooldown) and root.duration == 1.5 and root.name == "cooldown 1.5 s"


@pytest.mark.parametrize("body, line, column, message", [
    ("cooldown { wait(1 s) }", 2, 8, "cooldown needs seconds"),
    ("cooldown(0 s) { wait(1 s) }", 2, 17, "the cooldown must be positive"),
    ("cooldown(2 m) { wait(1 s) }", 2, 17, "the cooldown is a time: use s or ms, not m"),
    ("cooldown(1 s)", 2, 8, "cooldown has no child"),
    ("cooldown(true) { wait(1 s) }", 2, 17, "the cooldown must be a number, not a bool"),
    ("cooldown(1 s) {\n  wait(1 s)\n  wait(2 s)\n}", 4, 3, "cooldown takes exactly one child, not 2"),
])
def test_its_errors_are_located(check, body, line, column, message):
    (diagnostic,) = check(f"task t\ntree {{ {body} }}\n")
    assert (diagnostic.span.line, diagnostic.span.column, diagnostic.message) == (line, column, message)


def test_a_misspelt_keyword_is_a_syntax_error_with_a_hint(check):
    diagnostic = check("task t\ntree {\n    cooldwn(1 s) { wait(1 s) }\n}\n")[0]
    assert (diagnostic.span.line, diagnostic.span.column) == (3, 5)
    assert diagnostic.message.startswith("syntax error: unexpected 'cooldwn'")
    assert diagnostic.hint == "did you mean 'cooldown'?"


def test_yaml_errors_are_located(check):
    (diagnostic,) = check("task: t\ntree:\n  cooldown: -1 s\n  child: {wait: 1 s}\n", "yaml")
    assert (diagnostic.span.line, diagnostic.message) == (3, "the cooldown must be positive")


def test_the_schema_describes_it():
    jsonschema = pytest.importorskip("jsonschema")
    jsonschema.validate(yaml.safe_load(YAML), task_schema())
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate({"task": "t", "tree": {"cooldown": "1 s", "child": {"wait": 1}, "after": 2}},
                            task_schema())


def test_editors_complete_and_document_it(tmp_path):
    from skilldsl.lsp.analysis import analyse
    from skilldsl.lsp.completion import complete
    from skilldsl.lsp.symbols import lookup

    text = "task t\ntree {\n    coo\n}\n"
    symbols = {s.name: s for s in complete(analyse(tmp_path / "t.task", text), 3, 8)}
    assert symbols["cooldown"].kind == "node kind"
    assert symbols["cooldown"].detail == "cooldown(seconds) { child } (node)"
    assert lookup("cooldown", None).doc.startswith("Ticks the child; once the child has ended")
