"""Syntax errors: every one is reported, an unclosed bracket at its opener (issue 12)."""

from __future__ import annotations

from skilldsl.lang.brackets import match_brackets


def located(diagnostics):
    return [(d.span.line, d.span.column, d.message.split(";")[0]) for d in diagnostics]


def test_every_syntax_error_is_reported(check):
    text = ("task t\ntree {\n    sequence memory {\n        skill pick(goal = = tcp())\n        gripper\n"
            "    }\n    wait 1 s)\n}\n")
    assert located(check(text)) == [
        (4, 27, "syntax error: unexpected '='"),
        (6, 5, "syntax error: unexpected '}'"),
        (7, 10, "syntax error: unexpected '1'"),
        (7, 13, "')' closes nothing"),
    ]


def test_an_unclosed_bracket_is_reported_at_the_opener_and_its_consequences_are_not(check):
    text = ("task t\ntree {\n    sequence memory {\n        condition (1 + 2 > 0\n        wait(1 s)\n"
            "        look(\n    }\n}\n")
    assert located(check(text)) == [(4, 19, "'(' is never closed"), (6, 13, "'(' is never closed")]


def test_unclosed_braces_at_the_end_of_the_file(check):
    assert located(check("task t\ntree { sequence memory {\n  wait(1 s)\n")) == [
        (2, 6, "'{' is never closed"), (2, 24, "'{' is never closed")]


def test_an_unclosed_bracket_in_a_yaml_expression(check):
    assert located(check("task: t\ntree:\n  condition: 'near(tcp(), pose(box), 1 cm'\n", "yaml")) == [
        (3, 19, "'(' is never closed")]


def test_brackets_in_strings_and_comments_are_ignored_and_repair_keeps_lines():
    report = match_brackets('a("(", \'{\') # (\nf([1, 2)\n')
    assert report.errors == [("'[' is never closed", 2, 3)]
    assert report.text.splitlines() == ['a("(", \'{\') # (', "f([1, 2])"]
