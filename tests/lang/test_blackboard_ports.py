"""Blackboard entries, ports and remapping (issue 12), in the language: both syntaxes give one AST, fmt prints
them back there and back (comments kept), the node-kind table declares the ports, and check reports each
rule's violation at the place it happens."""

from __future__ import annotations

import json

import jsonschema
import pytest
import yaml
from lang_helpers import COUNT_SUBTREE, diagnostics, parse

from skilldsl.lang import ast
from skilldsl.lang.comments import attach
from skilldsl.lang.format import to_task, to_yaml
from skilldsl.lang.kinds import Port, node_kinds
from skilldsl.lang.schema import task_schema

TASK = """task t

marker cup = 3

blackboard {
    # entries the tree shares
    picks: number = 0
    # written by the subtree
    where: vector
}

""" + COUNT_SUBTREE + """
subtree twice(inout total: number, out at: vector) autoremap {
    sequence memory {
        subtree count(n = bb.total, last = bb.at)
        subtree count(n = bb.total, step = 10)
    }
}

tree {
    sequence memory {
        subtree twice(total = bb.picks, at = bb.where)
        condition bb.where.x == 1
    }
}
"""

YAML = """task: t
markers:
  cup: 3
blackboard:
  picks: {type: number, default: 0}
  where: vector
subtrees:
  count:
    params:
      n: {type: number, port: inout}
      last: {type: vector, port: out}
      step: {type: number, default: 1, port: in}
    tree:
      sequence: memory
      children:
      - {set: mine, value: 5}
      - {set: n, value: bb.n + bb.step}
      - {set: last, value: '(bb.n, bb.mine, 0)'}
  twice:
    params:
      total: {type: number, port: inout}
      at: {type: vector, port: out}
    scope: autoremap
    tree:
      sequence: memory
      children:
      - {subtree: count, n: bb.total, last: bb.at}
      - {subtree: count, n: bb.total, step: 10}
tree:
  sequence: memory
  children:
  - {subtree: twice, total: bb.picks, at: bb.where}
  - condition: bb.where.x == 1
"""


def fmt(text: str, source: str, target: str) -> str:
    task = parse(text, source)
    comments = attach(task, text, source)
    return to_yaml(task, comments) if target == "yaml" else to_task(task, comments)


def test_both_syntaxes_give_one_ast():
    task = parse(TASK)
    assert parse(YAML, "yaml") == task
    assert task.blackboard == (ast.Param("picks", "number", ast.Number(0)), ast.Param("where", "vector"))
    count, twice = task.subtrees
    assert [(p.name, p.port) for p in count.params] == [("n", "inout"), ("last", "out"), ("step", "in")]
    assert count.scope is None and count.scoped and twice.scope == "autoremap"


def test_fmt_round_trips_in_both_directions_with_comments():
    assert fmt(TASK, "task", "task") == TASK
    yaml_text = fmt(TASK, "task", "yaml")
    assert "blackboard:\n  # entries the tree shares\n  picks:" in yaml_text
    assert "  # written by the subtree\n  where:" in yaml_text
    assert parse(yaml_text, "yaml") == parse(TASK)
    assert fmt(yaml_text, "yaml", "task") == TASK
    above = TASK.replace("blackboard {\n    # entries the tree shares\n", "# entries the tree shares\nblackboard {\n")
    assert fmt(above, "task", "task") == TASK  # a comment above the block goes above its first entry
    assert parse(fmt(YAML, "yaml", "yaml"), "yaml") == parse(YAML, "yaml")


def test_the_yaml_form_satisfies_the_schema_and_a_wrong_direction_does_not():
    schema = task_schema()
    document = yaml.safe_load(YAML)
    jsonschema.validate(document, schema)
    document["subtrees"]["count"]["params"]["n"]["port"] = "sideways"
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(document, schema)
    document = yaml.safe_load(YAML)
    document["blackboard"]["picks"]["port"] = "in"  # entries are not ports
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(json.loads(json.dumps(document)), schema)


def test_the_node_kind_table_declares_the_ports():
    kinds = node_kinds()
    assert [p.field for p in kinds["set"].ports] == ["key", "more"]
    assert kinds["predict"].ports == (Port("outputs", "out", "number", of="policy", doc="one entry each"),)
    assert {p.of for p in (*kinds["subtree"].ports, *kinds["action"].ports, *kinds["learn"].ports)} == \
        {"subtree", "action", "policy"}
    assert "Blackboard ports:" in kinds["predict"].documentation  # what hover shows
    with pytest.raises(ValueError):
        Port("x", "sideways")


def located(tmp_path, text: str, syntax: str = "task") -> list[tuple[int, int, str]]:
    return [(d.span.line, d.span.column, d.message) for d in diagnostics(text, syntax, tmp_path)]


def at(text: str, snippet: str, offset: int = 0) -> tuple[int, int]:
    index = text.index(snippet) + offset
    line = text.count("\n", 0, index) + 1
    return line, index - (text.rfind("\n", 0, index) + 1) + 1


BAD = """task t

blackboard {
    picks: number = 0
    where: vector
    ready: bool
}

subtree grasp(in obj: number, out at: vector, inout n: number) {
    sequence memory {
        set bb.obj = 2
        set bb.at = (bb.obj, 0, 0)
        @on_success(bb.n = true)
        condition bb.n > 0
    }
}

tree {
    sequence memory {
        condition bb.where.x > 0
        set bb.picks = "many"
        set bb.nope = 1
        condition bb.pics > 1
        subtree grasp(obj = 1, at = bb.picks, n = 3)
        subtree grasp(obj = 1, at = bb.where, n = bb.picks)
        condition bb.ready
    }
}
"""


def test_each_rule_is_a_check_error_at_its_place(tmp_path):
    found = located(tmp_path, BAD)
    expected = [
        (*at(BAD, "set bb.obj"), "bb.obj is an input port of subtree 'grasp': it cannot be written"),
        (*at(BAD, "bb.n = true", 3), "bb.n is a number, not a bool"),
        (*at(BAD, "bb.where.x > 0"), "bb.where is read before anything writes it"),
        (*at(BAD, 'set bb.picks = "many"'), "bb.picks is a number, not a string"),
        (*at(BAD, "set bb.nope"), "unknown blackboard entry 'bb.nope'"),
        (*at(BAD, "bb.pics"), "unknown blackboard entry 'bb.pics'"),
        (*at(BAD, "bb.picks, n = 3"), "out port 'at' is a vector, but bb.picks is a number"),
        (*at(BAD, "3)\n"), "inout port 'n' is connected to a blackboard entry, not a value"),
        (*at(BAD, "bb.ready\n"), "bb.ready is read before anything writes it"),
    ]
    assert sorted(found) == sorted(expected)


def test_undeclared_entries_come_with_a_suggestion(tmp_path):
    (diagnostic,) = [d for d in diagnostics(BAD, "task", tmp_path) if "pics" in d.message]
    assert "bb.picks" in diagnostic.hint


def test_a_write_earlier_in_the_tree_lets_a_read_through_at_any_depth(tmp_path):
    text = BAD.replace("        condition bb.ready\n", "        set bb.ready = true\n        condition bb.ready\n")
    assert not any("ready" in m for *_, m in located(tmp_path, text))
    # the second call's body reads bb.at -> bb.where, written by the first call's body: no error for it
    assert not any("bb.at" in m for *_, m in located(tmp_path, text))


DEPTH_TWO = """task t

blackboard {
    result: number
}

subtree inner(out value: number) {
    set bb.value = 1
}

subtree reader(in seen: number) {
    condition bb.seen > 0
}

subtree outer(out got: number) {
    sequence memory {
        subtree reader(seen = bb.got)
        subtree inner(value = bb.got)
    }
}

tree {
    subtree outer(got = bb.result)
}
"""


def test_a_read_through_two_remappings_before_the_write_is_reported_at_the_read(tmp_path):
    assert located(tmp_path, DEPTH_TWO) == [
        (*at(DEPTH_TWO, "bb.seen > 0"), "bb.seen (remapped to bb.result) is read before anything writes it")]
    swapped = DEPTH_TWO.replace("""        subtree reader(seen = bb.got)
        subtree inner(value = bb.got)""", """        subtree inner(value = bb.got)
        subtree reader(seen = bb.got)""")
    assert (tmp_path / "ok.task").write_text(swapped) and not located_ok(tmp_path / "ok.task")


def located_ok(path) -> list:
    from skilldsl.lang.loader import check_file

    return check_file(path)


DECLARATIONS = """task t

blackboard {
    a: number = 1
    a: bool
    p: pose = pose(cup)
    v: vector = 3
}

marker cup = 3

subtree s(out o: number = 2, in i: number = "x") {
    condition bb.i > 0
}

tree {
    subtree s(o = 4)
}
"""


def test_declarations_are_checked(tmp_path):
    assert sorted(located(tmp_path, DECLARATIONS)) == sorted([
        (*at(DECLARATIONS, "a: bool"), "duplicate blackboard entry 'a' (first declared at "
                                        f"{tmp_path / 't.task'}:4:5)"),
        (*at(DECLARATIONS, "pose(cup)"), "the default of bb.p must be known before the run"),
        (*at(DECLARATIONS, "3\n}"), "the default of bb.v must be a vector, not a number"),
        (*at(DECLARATIONS, "2, in"), "out port 'o' takes no default: the call connects it to an entry"),
        (*at(DECLARATIONS, '"x"'), "the default of port 'i' must be a number, not a string"),
        (*at(DECLARATIONS, "4)"), "out port 'o' is connected to a blackboard entry, not a value"),
    ])


def test_yaml_mistakes_are_located(tmp_path):
    text = YAML.replace("port: inout}\n      last", "port: sideways}\n      last").replace(
        "scope: autoremap", "scope: everywhere")
    found = located(tmp_path, text, "yaml")
    assert (*at(text, "sideways"), "unknown port direction 'sideways'") in found
    assert (*at(text, "everywhere"), "unknown subtree scope 'everywhere'") in found
    entry_port = YAML.replace("picks: {type: number, default: 0}", "picks: {type: number, port: in}")
    assert located(tmp_path, entry_port, "yaml") == [
        (*at(entry_port, "port: in}"), "unknown key 'port' of blackboard entry 'picks'"),
        # without its default, bb.picks is read (through two remappings) before anything writes it
        (*at(entry_port, "bb.n + bb.step"), "bb.n (remapped to bb.picks) is read before anything writes it")]


def test_without_a_blackboard_block_nothing_changes(tmp_path):
    """A task that declares no entries, and subtrees without ports, use the blackboard as before: one shared
    by the whole tree, any name, read before written allowed (a run-time FAILURE, as before)."""
    text = """task t

subtree bump() {
    set bb.n = bb.n + 1
}

tree {
    sequence memory {
        condition bb.unset_yet
        set bb.n = 0
        subtree bump()
    }
}
"""
    path = tmp_path / "plain.task"
    path.write_text(text)
    assert located_ok(path) == []
    assert not parse(text).subtrees[0].scoped


def test_the_language_server_completes_and_documents_entries_and_ports(tmp_path):
    from skilldsl.lsp.analysis import analyse
    from skilldsl.lsp.completion import complete
    from skilldsl.lsp.symbols import lookup

    path = tmp_path / "t.task"
    path.write_text(TASK)
    analysis = analyse(path, TASK)
    assert analysis.diagnostics == []
    line, column = at(TASK, "bb.where.x", 3)
    details = {s.name: s.detail for s in complete(analysis, line, column)}
    assert details["bb.picks"] == "bb.picks: number = 0" and details["bb.where"] == "bb.where: vector"
    assert details["bb.last"] == "bb.last: vector"
    assert lookup("bb.last", analysis.task).doc == "out port of subtree count"
    line, column = at(TASK, "subtree twice(", len("subtree twice("))
    assert {s.name: s.detail for s in complete(analysis, line, column)} == {
        "total": "inout total: number", "at": "out at: vector"}
    assert lookup("bb.picks", analysis.task).doc == "declared blackboard entry"


PREDICT = """task t

blackboard {
    dx: vector
}

policy p {
    inputs: [force()]
    outputs: [dx]
}

tree {
    predict p
}
"""


def test_a_policy_output_is_a_number_port(tmp_path):
    assert located(tmp_path, PREDICT) == [(*at(PREDICT, "predict p"), "bb.dx is a vector, not a number")]


def test_a_port_connected_to_an_undeclared_entry_is_reported_once_at_the_call(tmp_path):
    text = DEPTH_TWO.replace("subtree outer(got = bb.result)", "subtree outer(got = bb.reslt)")
    assert located(tmp_path, text) == [(*at(text, "bb.reslt"), "unknown blackboard entry 'bb.reslt'")]


def test_an_output_port_cannot_be_connected_to_an_input_port(tmp_path):
    text = DEPTH_TWO.replace("subtree outer(out got: number)", "subtree outer(in got: number)").replace(
        "        subtree reader(seen = bb.got)\n", "")
    assert located(tmp_path, text) == [
        (*at(text, "bb.got)"), "out port 'value' is connected to bb.got, an input port of subtree 'outer': "
                                "it cannot be written")]


def test_a_declared_entry_is_read_with_its_type(tmp_path):
    text = """task t

blackboard {
    picks: number = 0
    at: pose = pose((0, 0, 0))
}

tree {
    sequence memory {
        condition bb.picks == "a"
        condition bb.at.position > 1
        condition bb.at.z > 0 and bb.picks < 3
    }
}
"""
    assert located(tmp_path, text) == [
        (*at(text, 'bb.picks == "a"'), "cannot compare a number with a string"),
        (*at(text, "bb.at.position"), "the operands of '>' must be a number, not a vector")]


class Stamp(ast.Decorator):
    """Writes the robot time when its child ends to the entry its argument names (a plugin's kind, for this test)."""

    into: ast.Expr | None = None


@pytest.fixture
def stamp():
    from skilldsl.lang import kinds

    kinds.add_node_kind(kinds.NodeKind("stamp", Stamp, kinds.Argument("into"), compile=lambda compiler, node: None,
                                       ports=(Port("into", "out", "number", field="into"),)))
    try:
        yield
    finally:
        kinds.remove_node_kind("stamp")


def test_a_plugins_kind_declares_a_port_that_check_follows(tmp_path, stamp):
    text = """task t

blackboard {
    t: number
    v: vector
}

tree {
    sequence memory {
        stamp(bb.t) {
            condition bb.t > 0
        }
        condition bb.t > 1
        stamp(bb.v) {
            wait(1 s)
        }
    }
}
"""
    assert located(tmp_path, text) == [(*at(text, "bb.t > 0"), "bb.t is read before anything writes it"),
                                       (*at(text, "bb.v)"), "bb.v is a vector, not a number")]
