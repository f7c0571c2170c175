"""Every construct parses in both syntaxes to the same, expected AST."""

from __future__ import annotations

import pytest
from lang_helpers import parse

from skilldsl.lang import ast as A


def tree(task_body: str, yaml_body: str):
    """(AST from the .task snippet, AST from the YAML snippet) of the tree of a minimal task."""
    t = parse(f"task t\ntree {{\n{task_body}\n}}\n")
    y = parse("task: t\ntree:\n" + "\n".join("  " + line for line in yaml_body.strip("\n").splitlines()) + "\n",
              "yaml")
    return t.tree, y.tree


N = A.Number
CASES = [
    ("sequence memory \"s\" { wait(1 s) gripper open }",
     "sequence: memory\nname: s\nchildren: [{wait: 1 s}, {gripper: open}]",
     A.Sequence(children=(A.Wait(N(1, "s")), A.Gripper("open")), name="s", memory=True)),
    ("fallback reactive { condition holding() home }",
     "fallback: reactive\nchildren: [{condition: holding()}, {home: }]",
     A.Fallback(children=(A.Condition(A.Call("holding")), A.MoveHome()), memory=False)),
    ("parallel one { wait(1) wait(2) }",
     "parallel: one\nchildren: [{wait: 1}, {wait: 2}]",
     A.Parallel(children=(A.Wait(N(1)), A.Wait(N(2))), policy="one")),
    ("parallel threshold(success = 1, failure = 2) { wait(1) wait(2) }",
     "parallel: threshold\nsuccess: 1\nfailure: 2\nchildren: [{wait: 1}, {wait: 2}]",
     A.Parallel(children=(A.Wait(N(1)), A.Wait(N(2))), policy="threshold", success=N(1), failure=N(2))),
    ("retry(3) { look }", "retry: 3\nchild: {look: }", A.Retry(child=A.Look(), times=N(3))),
    ("repeat(2) { look(drink) }", "repeat: 2\nchild: {look: drink}",
     A.Repeat(child=A.Look((A.Name("drink"),)), times=N(2))),
    ("timeout(10 s) { home(duration = 3 s) }", "timeout: 10 s\nchild: {home: , duration: 3 s}",
     A.Timeout(child=A.MoveHome(N(3, "s")), seconds=N(10, "s"))),
    ("invert { condition holding() }", "invert: {condition: holding()}",
     A.Invert(child=A.Condition(A.Call("holding")))),
    ("force_success { wait(1) }", "force_success: {wait: 1}", A.ForceSuccess(child=A.Wait(N(1)))),
    ("force_failure { wait(1) }", "force_failure: {wait: 1}", A.ForceFailure(child=A.Wait(N(1)))),
    ("guard(marker_visible(box)) { wait(1) }", "guard: marker_visible(box)\nchild: {wait: 1}",
     A.Guard(child=A.Wait(N(1)), condition=A.Condition(A.Call("marker_visible", (A.Name("box"),))))),
    ("guard { look wait(1) }", "guard: {look: }\nchild: {wait: 1}",
     A.Guard(child=A.Wait(N(1)), condition=A.Look())),
    ("learn p(relabel = success_offset, point = tcp().position) { predict p }",
     "learn: p\nrelabel: success_offset\npoint: tcp().position\nchild: {predict: p}",
     A.Learn(child=A.Predict("p"), policy="p", relabel="success_offset",
             point=A.Attribute(A.Call("tcp"), "position"))),
    ("skill pick(goal = pose(drink), start = tcp(), duration = 8 s, shape_scale = 1.5)",
     "skill: pick\ngoal: pose(drink)\nstart: tcp()\nduration: 8 s\nshape_scale: 1.5",
     A.SkillCall("pick", A.Call("pose", (A.Name("drink"),)), A.Call("tcp"),
                 (A.Option("duration", N(8, "s")), A.Option("shape_scale", N(1.5))))),
    ("gripper close", "gripper: close", A.Gripper("close")),
    ("home", "home:", A.MoveHome()),
    ("look(drink, box)", "look: [drink, box]", A.Look((A.Name("drink"), A.Name("box")))),
    ("set bb.count = bb.count + 1", "set: count\nvalue: bb.count + 1",
     A.SetBlackboard("count", A.Binary("+", A.Blackboard("count"), N(1)))),
    ("predict offsets", "predict: offsets", A.Predict("offsets")),
    ("action push(distance = 0.1)", "action: push\ndistance: 0.1",
     A.ActionCall("push", (A.Option("distance", N(0.1)),))),
    ("subtree grab(obj = drink)", "subtree: grab\nobj: drink",
     A.SubtreeCall("grab", (A.Option("obj", A.Name("drink")),))),
    ("condition bb.n >= 2 and not holding()", "condition: bb.n >= 2 and not holding()",
     A.Condition(A.Binary("and", A.Binary(">=", A.Blackboard("n"), N(2)), A.Unary("not", A.Call("holding"))))),
]


@pytest.mark.parametrize("task_text, yaml_text, expected", CASES, ids=[c[0].split("(")[0].split()[0] + str(i)
                                                                      for i, c in enumerate(CASES)])
def test_node_in_both_syntaxes(task_text, yaml_text, expected):
    from_task, from_yaml = tree(task_text, yaml_text)
    assert from_task == expected
    assert from_yaml == expected


def test_declarations_in_both_syntaxes():
    task_text = """
task demo
include "lib.task"
param m: marker = drink
param d: number = 2 s
param v: vector = (0.1, 0.2, 0.3)
param ok: bool = false
param s: string = "hello"
param p: pose = pose((0.3, 0, 0.2))
marker drink = 7
skill pick { path: "skills/pick", encoder: gmr, hyperparameters: { n_components: 5, hidden: [64, 64] },
             params: { duration: 10 s } }
policy bls { inputs: [force()], outputs: [dx, dy], hyperparameters: { ridge: 0.001 }, data: "init.csv" }
subtree grab(obj: marker, h: number = 0.1) { skill pick(goal = pose(obj)) }
tree { subtree grab(obj = m) }
"""
    yaml_text = """
task: demo
include: lib.task
params:
  m: {type: marker, default: drink}
  d: {type: number, default: 2 s}
  v: {type: vector, default: "(0.1, 0.2, 0.3)"}
  ok: {type: bool, default: false}
  s: {type: string, default: '"hello"'}
  p: {type: pose, default: "pose((0.3, 0, 0.2))"}
markers: {drink: 7}
skills:
  pick: {path: skills/pick, encoder: gmr, hyperparameters: {n_components: 5, hidden: [64, 64]},
         params: {duration: 10 s}}
policies:
  bls: {inputs: ["force()"], outputs: [dx, dy], hyperparameters: {ridge: 0.001}, data: init.csv}
subtrees:
  grab:
    params: {obj: marker, h: {type: number, default: 0.1}}
    tree: {skill: pick, goal: pose(obj)}
tree: {subtree: grab, obj: m}
"""
    a, b = parse(task_text), parse(yaml_text, "yaml")
    assert a == b
    assert a.includes == (A.Include("lib.task"),)
    assert [p.type for p in a.params] == ["marker", "number", "vector", "bool", "string", "pose"]
    assert a.param("s").default == A.String("hello")
    assert a.marker_ids == {"drink": 7}
    assert a.skill("pick") == A.Skill("pick", "skills/pick", "gmr",
                                      (A.Option("n_components", N(5)),
                                       A.Option("hidden", A.ListExpr((N(64), N(64))))),
                                      (A.Option("duration", N(2 * 5, "s")),))
    assert a.policy("bls") == A.Policy("bls", (A.Call("force"),), ("dx", "dy"), (A.Option("ridge", N(0.001)),),
                                       "init.csv")
    assert a.subtree("grab").params == (A.Param("obj", "marker"), A.Param("h", "number", N(0.1)))


def test_spans_point_at_the_source():
    t = parse("task t\ntree {\n  sequence memory {\n    wait(2 s)\n  }\n}\n")
    wait = t.tree.children[0]
    assert (wait.span.line, wait.span.column) == (4, 5)
    assert (wait.seconds.span.line, wait.seconds.span.column) == (4, 10)
    y = parse("task: t\ntree:\n  sequence: memory\n  children:\n    - wait: \"2 s\"\n", "yaml")
    wait = y.tree.children[0]
    assert (wait.span.line, wait.span.column) == (5, 7)
    assert (wait.seconds.span.line, wait.seconds.span.column) == (5, 14)  # inside the quotes


def test_negative_literals_are_numbers_and_negations_stay():
    t = parse("task t\ntree { set bb.a = -3 - -(2) * -x }\nparam x: number = 1")
    value = t.tree.value
    assert value == A.Binary("-", N(-3), A.Binary("*", A.Unary("-", N(2)), A.Unary("-", A.Name("x"))))


def test_precedence():
    t = parse("task t\ntree { condition 1 + 2 * 3 > 4 or bb.a and not bb.b }")
    expected = A.Binary("or", A.Binary(">", A.Binary("+", N(1), A.Binary("*", N(2), N(3))), N(4)),
                        A.Binary("and", A.Blackboard("a"), A.Unary("not", A.Blackboard("b"))))
    assert t.tree.expr == expected


def test_comments_and_keywords_as_names():
    t = parse("# header\ntask t  # trailing\nparam skill: number = 1  # a parameter named like a keyword\n"
              "tree { condition skill > 0 }")
    assert t.param("skill") is not None
    assert t.tree.expr == A.Binary(">", A.Name("skill"), N(1 - 1))
