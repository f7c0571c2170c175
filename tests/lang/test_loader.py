"""Loading: extension dispatch, includes (relative paths, cycles, missing files), robustness, overrides."""

from __future__ import annotations

import pytest
from lang_helpers import make_skill

from skilldsl.errors import UserError
from skilldsl.lang import ast as A
from skilldsl.lang.errors import TaskError
from skilldsl.lang.loader import apply_overrides, load_task, parse_param_override


def write(folder, name, text):
    path = folder / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def messages(path):
    with pytest.raises(TaskError) as info:
        load_task(path)
    return [(d.span.path.rsplit("/", 1)[-1], d.span.line, d.span.column, d.message) for d in info.value.diagnostics]


def test_include_merges_declarations_with_paths_relative_to_the_includer(tmp_path):
    make_skill(tmp_path / "lib" / "skills" / "reach")
    write(tmp_path, "lib/common.yaml", "markers: {box: 2}\nskills:\n  reach: {path: skills/reach}\n")
    main = write(tmp_path, "main.task", 'task m\ninclude "lib/common.yaml"\n'
                 "tree { skill reach(goal = pose(box)) }\n")
    task = load_task(main)
    assert task.marker_ids == {"box": 2}
    assert task.skill("reach").path == "lib/skills/reach"
    assert task.includes == (A.Include("lib/common.yaml"),)


def test_include_cycle_and_missing_file_are_reported_at_the_include(tmp_path):
    write(tmp_path, "a.task", 'include "b.task"\nmarker m = 1\n')
    write(tmp_path, "b.task", 'include "a.task"\n')
    main = write(tmp_path, "main.task", 'task t\ninclude "a.task"\ninclude "nope.task"\ntree { look(m) }\n')
    found = messages(main)
    assert ("b.task", 1, 9, "include cycle: a.task -> b.task -> a.task") in found
    assert ("main.task", 3, 9, "included file not found: nope.task") in found


def test_errors_inside_an_included_file_carry_its_path(tmp_path):
    write(tmp_path, "lib.task", "marker m = 1\nsubtree s() { look(q) }\n")
    main = write(tmp_path, "main.task", 'task t\ninclude "lib.task"\ntree { subtree s() }\n')
    assert ("lib.task", 2, 20, "unknown parameter or marker 'q'") in messages(main)


def test_duplicate_across_files(tmp_path):
    write(tmp_path, "lib.task", "marker m = 1\n")
    main = write(tmp_path, "main.task", 'task t\ninclude "lib.task"\nmarker m = 3\ntree { look(m) }\n')
    assert any(f == "main.task" and "duplicate marker 'm'" in msg for f, _, _, msg in messages(main))


@pytest.mark.parametrize("name, data, fragment", [
    ("x.txt", b"task t", "unknown task file type '.txt'"),
    ("x.task", b"task t\x00", "not a text file"),
    ("x.task", b"task \xff\xfe", "not UTF-8 text"),
    ("x.yaml", b"", "empty task file"),
    ("x.task", b"  # nothing\n", "empty task file"),
    ("x.yaml", b"- a\n- b\n", "a task file is a mapping"),
    ("x.yaml", b"task: [unclosed\n", "YAML syntax error"),
    ("x.task", b"(" * 5000, "nesting deeper than"),
    ("x.yaml", b"[" * 5000, "nesting deeper than"),
    ("x.task", b"task t tree { condition " + b"1 + " * 3000 + b"1 }", None),
    ("x.yaml", b"a: &a [1, 2]\nb: &b [*a, *a, *a]\nc: [*b, *b, *b]\n", "aliases are not supported"),
])
def test_hostile_input_gives_a_diagnostic(tmp_path, name, data, fragment):
    path = tmp_path / name
    path.write_bytes(data)
    with pytest.raises(TaskError) as info:
        load_task(path)
    if fragment:
        assert any(fragment in d.message for d in info.value.diagnostics), info.value.diagnostics


def test_missing_file(tmp_path):
    assert "file not found" in messages_any(tmp_path / "none.task")


def messages_any(path):
    with pytest.raises(TaskError) as info:
        load_task(path)
    return " ".join(d.message for d in info.value.diagnostics)


TASK = """task t
param n: number = 1
param on: bool = false
param label: string = "a"
param target: marker = box
param offset: vector = (0, 0, 0)
param goal: pose = pose(box)
marker box = 2
marker cup = 5
tree { wait(n) }
"""


@pytest.mark.parametrize("text, expected", [
    ("n=2.5", A.Number(2.5)),
    ("n=10 s", A.Number(10, "s")),
    ("on=yes", A.Bool(True)),
    ("on=False", A.Bool(False)),
    ("label=hello world", A.String("hello world")),
    ("target=cup", A.Name("cup")),
    ("target=5", A.Name("cup")),
    ("offset=0.1,0.2,-0.3", A.Vector((A.Number(0.1), A.Number(0.2), A.Number(-0.3)))),
    ("offset=(1, 2, 3)", A.Vector((A.Number(1), A.Number(2), A.Number(3)))),
    ("goal=pose(cup).offset(0, 0, 0.1)", A.Method(A.Call("pose", (A.Name("cup"),)), "offset",
                                                  (A.Number(0), A.Number(0), A.Number(0.1)))),
    ("goal=0.3,0,0.2", A.Call("pose", (A.Vector((A.Number(0.3), A.Number(0), A.Number(0.2))),))),
])
def test_param_override_converts_by_type(tmp_path, text, expected):
    task = load_task(write(tmp_path, "t.task", TASK))
    name, value = parse_param_override(text, task)
    assert value == expected
    assert apply_overrides(task, [text]).param(name).default == expected


@pytest.mark.parametrize("text, fragment", [
    ("n", "expects name=value"),
    ("nn=1", "no parameter 'nn'; did you mean 'n'?"),
    ("zzz=1", "(parameters: n, on, label, target, offset, goal)"),
    ("n=abc", "expected a number"),
    ("on=maybe", "expected true or false"),
    ("target=7", "no marker '7'"),
    ("offset=1,2", "a vector has 3 components"),
    ("goal=pose(nothing)", "unknown parameter or marker 'nothing'"),
    ("n=1 +", "syntax error"),
])
def test_param_override_errors(tmp_path, text, fragment):
    task = load_task(write(tmp_path, "t.task", TASK))
    with pytest.raises(UserError) as info:
        parse_param_override(text, task)
    assert fragment in str(info.value)


def test_import_registers_conditions_before_validation(tmp_path, monkeypatch):
    from skilldsl.lang import registry

    write(tmp_path, "my_ext_for_test.py", "from skilldsl.lang.registry import register_condition\n"
                                          "register_condition('cup_full', ('marker',))\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    main = write(tmp_path, "main.task", "task t\nimport my_ext_for_test\nmarker cup = 1\n"
                                        "tree { condition cup_full(cup) }\n")
    try:
        task = load_task(main)
        assert task.imports == (A.Import("my_ext_for_test"),)
    finally:
        registry.unregister("cup_full")


def test_import_failures_are_diagnostics(tmp_path, monkeypatch):
    write(tmp_path, "broken_ext_for_test.py", "raise RuntimeError('boom')\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    main = write(tmp_path, "main.yaml", "task: t\nimport: [no_such_module_xyz, broken_ext_for_test]\n"
                                        "tree: {wait: 1}\n")
    found = messages(main)
    assert ("main.yaml", 2, 10, "module 'no_such_module_xyz' not found") in found
    assert ("main.yaml", 2, 30, "importing module 'broken_ext_for_test' failed: RuntimeError: boom") in found
