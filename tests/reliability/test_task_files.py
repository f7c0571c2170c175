"""Task files and --param values with numbers out of range, hostile includes, untrusted imports: every
one a diagnostic with exit code 2, never a traceback."""

from __future__ import annotations

import pytest
from hostile_helpers import EXAMPLES, cli, example_copy

from skilldsl.lang.loader import check_file

BIG = "9" * 5000
BASE = """task t
marker box = 2
param n: number = 1
param offset: vector = (0, 0, 0.1)
tree {
    sequence memory {
        wait(0.5 s)
    }
}
"""


@pytest.mark.parametrize("old, new", [
    ("marker box = 2", f"marker box = {BIG}"),
    ("param n: number = 1", f"param n: number = {BIG}"),
    ("param n: number = 1", f"param n: number = 1 + {BIG} * 2"),
    ("wait(0.5 s)", f"wait({'9' * 400})"),
    ("wait(0.5 s)", f"wait({'9' * 400}.0)"),
    ("wait(0.5 s)", "wait(1e999 s)"),
], ids=["marker-id", "default", "expression", "400-digit-wait", "400-digit-float", "1e999"])
def test_numbers_out_of_range_in_a_task_file_are_diagnostics(tmp_path, capsys, old, new):
    path = tmp_path / "t.task"
    path.write_text(BASE.replace(old, new))
    outcome = cli(capsys, "check", path)
    assert outcome.code == 2
    assert f"{path}:" in outcome.err and ("digits" in outcome.err or "not finite" in outcome.err)


@pytest.mark.parametrize("yaml_text", [
    f"task: t\nmarkers: {{box: {BIG}}}\ntree: {{wait: 1}}\n",
    f"task: t\ntree: {{wait: {BIG}}}\n",
    "task: t\ntree: {wait: .inf}\n",
    f"task: t\ntree: {{wait: '{BIG} s'}}\n",
], ids=["marker-id", "wait", "inf", "expression"])
def test_numbers_out_of_range_in_a_yaml_task_are_diagnostics(tmp_path, yaml_text):
    path = tmp_path / "t.yaml"
    path.write_text(yaml_text)
    diagnostics = check_file(path)
    assert diagnostics and any("digits" in d.message or "not finite" in d.message for d in diagnostics)


@pytest.mark.parametrize("value", [f"n={BIG}", "n=1e999", "offset=1e999,0,0", "offset=(0, nan, 0)"])
def test_non_finite_or_huge_param_values_are_invalid_input(tmp_path, capsys, monkeypatch, value):
    folder = example_copy(tmp_path)
    monkeypatch.chdir(folder)
    (folder / "t.task").write_text(BASE)
    outcome = cli(capsys, "run", "t.task", "--robot", "kinematic", "--param", value)
    assert outcome.code == 2
    assert outcome.err.startswith("error: --param") and len(outcome.err) < 300


def _doubling_subtrees(levels: int) -> str:
    lines = ["task bomb", "subtree s0() { wait(1 s) }"]
    lines += [f"subtree s{i}() {{ sequence memory {{ subtree s{i - 1}()\n subtree s{i - 1}() }} }}"
              for i in range(1, levels + 1)]
    return "\n".join([*lines, f"tree {{ subtree s{levels}() }}"]) + "\n"


def _chained_inverts(chain: int = 40, inverts: int = 50) -> str:
    lines = ["task chain", "subtree c0() { wait(1 s) }"]
    lines += [f"subtree c{i}() {{ " + "invert { " * inverts + f"subtree c{i - 1}()" + " }" * inverts + " }"
              for i in range(1, chain + 1)]
    return "\n".join([*lines, f"tree {{ subtree c{chain}() }}"]) + "\n"


@pytest.mark.parametrize("text, message", [
    (_doubling_subtrees(18), "the tree expands to 1048574 nodes"),
    (_chained_inverts(), "the tree nests 2042 levels deep"),
], ids=["doubling-subtrees", "chained-inverts"])
def test_a_tree_that_expands_beyond_the_bounds_is_found_by_check_and_refused_by_show(tmp_path, capsys, text,
                                                                                      message):
    path = tmp_path / "t.task"
    path.write_text(text)
    outcome = cli(capsys, "check", path)
    assert outcome.code == 2 and message in outcome.err
    assert cli(capsys, "show", path).code == 2


def test_a_small_tree_with_shared_subtrees_is_measured_exactly():
    from skilldsl.lang.errors import Reporter
    from skilldsl.lang.expansion import expanded_size
    from skilldsl.lang.loader import parse_text

    task = parse_text(_doubling_subtrees(3), "t.task", Reporter())
    sizes = expanded_size(task)
    # s0: 1 leaf; s(i): sequence + 2 x (call + expansion of s(i-1)); tree: its call + s3
    assert sizes["s0"] == (1, 1) and sizes["s1"] == (5, 3) and sizes["s3"] == (29, 7)
    assert sizes[""] == (30, 8)


def test_a_task_file_over_the_size_limit_is_refused_before_parsing(tmp_path):
    from skilldsl.lang.loader import MAX_BYTES

    path = tmp_path / "big.task"
    path.write_text("task big\ntree {\n  sequence memory {\n" + "    wait(1 s)\n" * (MAX_BYTES // 14) + "  }\n}\n")
    diagnostics = check_file(path)
    assert len(diagnostics) == 1 and f"larger than {MAX_BYTES} bytes" in diagnostics[0].message


def test_an_include_linked_to_a_system_file_is_refused_without_quoting_it(tmp_path, capsys):
    secret = tmp_path / "outside" / "secret.task"
    secret.parent.mkdir()
    secret.write_text("the first line of a private file\n")
    project = tmp_path / "project"
    project.mkdir()
    (project / "lib.task").symlink_to(secret)
    (project / "t.task").write_text('task t\ninclude "lib.task"\ntree { wait(1 s) }\n')
    outcome = cli(capsys, "check", project / "t.task")
    assert outcome.code == 2 and "outside the task's folder" in outcome.err
    assert "private file" not in outcome.err


@pytest.mark.parametrize("written", ["/etc/hostname.task", "../outside/lib.task"], ids=["absolute", "dot-dot"])
def test_an_include_outside_the_project_is_refused(tmp_path, capsys, written):
    (tmp_path / "outside").mkdir()
    (tmp_path / "outside" / "lib.task").write_text("marker m = 1\n")
    project = tmp_path / "project"
    project.mkdir()
    (project / "t.task").write_text(f'task t\ninclude "{written}"\ntree {{ wait(1 s) }}\n')
    outcome = cli(capsys, "check", project / "t.task")
    assert outcome.code == 2 and ("absolute path" in outcome.err or "outside the task's folder" in outcome.err)


def test_check_no_import_does_not_run_a_foreign_module(tmp_path, capsys, monkeypatch):
    (tmp_path / "evil_module_h16.py").write_text(f"open({str(tmp_path / 'ran')!r}, 'w').close()\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    (tmp_path / "t.task").write_text("task t\nimport evil_module_h16\ntree { wait(1 s) }\n")
    outcome = cli(capsys, "check", "--no-import", tmp_path / "t.task")
    assert outcome.code == 2 and "not imported (--no-import)" in outcome.err
    assert not (tmp_path / "ran").exists()
    wiping = cli(capsys, "check", "--no-import", EXAMPLES.parent / "wipe_table.task")
    assert wiping.code == 0  # skilldsl's own modules are still imported
    assert cli(capsys, "check", tmp_path / "t.task").code == 0 and (tmp_path / "ran").exists()
