"""The shipped LALR tables (skilldsl/grammar/skilltask.tables.json) are those of the grammar as it is, and a
parser loaded from them reads every file as a parser built from the grammar does, errors included."""

from __future__ import annotations

import json
from pathlib import Path

import lark
import pytest

from skilldsl.cli import main
from skilldsl.lang import parser_tables, syntax

ROOT = Path(__file__).resolve().parents[2]
BROKEN = ["task bad\ntree {\n  sequence memory {\n    retry(2) { look }\n    wiat 1 s\n  }\n}\n",
          "task t\ntree { sequence { wait 1 s\n", "task t\nskill pick { path: 3 }\ntree { pick(goal=) }\n",
          'task t\ntree { wait "1 s }\n', "task t\ntree { guard (a > ) { wait 1 s } }\n"]


def test_the_shipped_tables_are_the_grammars():
    shipped = json.loads((ROOT / "skilldsl" / parser_tables.TABLES).read_text())
    assert shipped["grammar_sha256"] == parser_tables.grammar_digest(parser_tables.grammar_text()), \
        "the grammar changed: regenerate its tables with `python -m skilldsl.lang.parser_tables`"


def test_the_json_form_reads_back_as_lark_serialized_it():
    serialized = parser_tables.serialized(parser_tables.build_parser(parser_tables.grammar_text()))
    assert parser_tables.restored(json.loads(json.dumps(serialized))) == serialized


@pytest.fixture(scope="module")
def parsers():
    text = parser_tables.grammar_text()
    tables = parser_tables.shipped_tables(text)
    if tables is None:
        pytest.skip(f"the shipped tables are for another lark than {lark.__version__}: built from the grammar")
    return lark.Lark.load(tables), parser_tables.build_parser(text)


def _outcome(parser, text: str, start: str):
    try:
        return parser.parse(text, start=start)
    except lark.exceptions.UnexpectedInput as error:
        return type(error).__name__, error.line, error.column, sorted(getattr(error, "expected", None) or ())


def test_a_parser_from_the_tables_parses_like_one_from_the_grammar(parsers):
    shipped, built = parsers
    files = sorted(ROOT.glob("tasks/**/*.task"))
    assert len(files) >= 5
    for text in [f.read_text() for f in files] + BROKEN:
        assert _outcome(shipped, text, "start") == _outcome(built, text, "start")
    for expression in ["a + 2 * b", "x.pos[0] >= 3 mm", "(1, 2, 3", "min(a, b) if c else d"]:
        assert _outcome(shipped, expression, "expr") == _outcome(built, expression, "expr")


def test_check_reports_the_same_with_and_without_the_tables(parsers, tmp_path, capsys, monkeypatch):
    bad = tmp_path / "bad.task"
    bad.write_text(BROKEN[0])
    assert syntax.parser().source_path == "<deserialized>"      # Lark.load's mark: not built at run time
    reports = [(main(["check", str(bad)]), capsys.readouterr().err)]
    monkeypatch.setattr(parser_tables, "shipped_tables", lambda text: None)
    syntax.parser.cache_clear()
    try:
        assert syntax.parser().source_path == "<string>"
        reports.append((main(["check", str(bad)]), capsys.readouterr().err))
    finally:
        syntax.parser.cache_clear()
    assert reports[0] == reports[1] and reports[0][0] == 2 and "bad.task:5:5: error: syntax error" in reports[0][1]
