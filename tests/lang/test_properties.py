"""Property-based tests: random ASTs survive print-and-parse in both syntaxes; mutated files only ever give
diagnostics."""

from __future__ import annotations

import tempfile
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from lang_helpers import parse
from lang_strategies import exprs, tasks

from skilldsl.lang.errors import Reporter, TaskError
from skilldsl.lang.expressions import parse_expression
from skilldsl.lang.format import format_expr, to_task, to_yaml
from skilldsl.lang.loader import load_task, parse_text

EXAMPLES = sorted(p for p in (Path(__file__).parents[2] / "tasks").rglob("*") if p.suffix in (".task", ".yaml")
                  and "skills" not in p.parts)
FAST = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@FAST
@given(exprs)
def test_random_expressions_survive_print_and_parse(expr):
    reporter = Reporter()
    assert parse_expression(format_expr(expr), reporter) == expr, reporter.diagnostics


@FAST
@given(tasks)
def test_random_tasks_survive_the_task_syntax(task):
    text = to_task(task)
    assert parse(text, "task") == task, text


@FAST
@given(tasks)
def test_random_tasks_survive_the_yaml_syntax(task):
    text = to_yaml(task)
    assert parse(text, "yaml") == task, text


@FAST
@given(tasks)
def test_conversion_there_and_back(task):
    assert parse(to_task(parse(to_yaml(task), "yaml")), "task") == task


def _mutate(text: str, edits) -> str:
    chars = list(text)
    for position, insert, char in edits:
        if not chars:
            break
        i = position % (len(chars) + 1)
        if insert:
            chars.insert(i, char)
        elif i < len(chars):
            del chars[i]
    return "".join(chars)


edits = st.lists(st.tuples(st.integers(0, 10**6), st.booleans(),
                           st.sampled_from(list("{}()[]:,=.\"'-#\n\t *&!|>@`%") + ["a", "0", "\x00", "é"])),
                 min_size=1, max_size=6)


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from(EXAMPLES), edits)
def test_mutated_examples_only_give_diagnostics(example, edits):
    text = _mutate(example.read_text(), edits)
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / example.name
        path.write_text(text, encoding="utf-8", errors="surrogatepass")
        try:
            load_task(path)
        except TaskError as error:
            assert error.diagnostics
            error.render()
    reporter = Reporter()
    parse_text(text, "mutated" + example.suffix, reporter)  # must not raise either


@settings(max_examples=40, deadline=None)
@given(st.binary(max_size=200))
def test_binary_garbage_gives_diagnostics(data):
    with tempfile.TemporaryDirectory() as folder:
        for suffix in (".task", ".yaml"):
            path = Path(folder) / f"garbage{suffix}"
            path.write_bytes(data)
            try:
                load_task(path)
            except TaskError as error:
                assert error.diagnostics
                error.render()


@settings(max_examples=60, deadline=None)
@given(st.text(alphabet=st.sampled_from(list("task tree{}()[]:=,.\"'#\n -+*/<>!sequence memory skill wait 0123")),
               max_size=120))
def test_random_text_never_raises_anything_but_diagnostics(text):
    for syntax in ("task", "yaml"):
        parse_text(text, f"random.{syntax}", Reporter(), syntax)


def test_long_operator_chains_are_refused_not_crashing(tmp_path):
    path = tmp_path / "chain.task"
    path.write_text("task t\ntree { condition " + "1 + " * 450 + "1 > 0 }")
    try:
        load_task(path)
    except TaskError as error:
        assert "deeper than" in error.diagnostics[0].message
    else:
        raise AssertionError("a 450-deep expression was accepted")
