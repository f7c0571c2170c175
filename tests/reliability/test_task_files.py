"""Task files and --param values with numbers out of range, hostile includes, untrusted imports: every
one a diagnostic with exit code 2, never a traceback."""

from __future__ import annotations

import pytest
from hostile_helpers import cli, example_copy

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
